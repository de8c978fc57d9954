// the hybrid planner stepped (initialize / step returning the status, as in c++), its pushes and
// report, and the evaluations: the fig. 9 run (evaluate) and the pusher's (evaluate_pusher)
#include <filesystem>

#include "engine/hybrid/evaluation.h"
#include "engine/hybrid/hybrid_planner.h"
#include "engine/hybrid/report.h"
#include "engine/pusher/evaluation.h"
#include "python/src/bindings.h"

namespace pushtamp::python {

namespace {

using hybrid::HybridPlanner;

void BindEpisodePush(py::module_& m) {
  py::class_<pusher::EpisodePush>(m, "EpisodePush", "one push of a run: its flags, the solver's verdict after it, images")
      .def_property_readonly("action", [](const pusher::EpisodePush& e) { return ActionTuple(e.action); })
      .def_readonly("valid", &pusher::EpisodePush::valid)
      .def_readonly("valid_i", &pusher::EpisodePush::valid_i)
      .def_readonly("valid_e", &pusher::EpisodePush::valid_e)
      .def_readonly("valid_c", &pusher::EpisodePush::valid_c)
      .def_readonly("reason", &pusher::EpisodePush::reason)
      .def_readonly("scene_reset", &pusher::EpisodePush::scene_reset)
      .def_readonly("solver_called", &pusher::EpisodePush::solver_called)
      .def_readonly("solve_status", &pusher::EpisodePush::solve_status)
      .def_readonly("reward", &pusher::EpisodePush::reward)
      .def_property_readonly("objects_before", [](const pusher::EpisodePush& e) { return BinaryImage(e.objects_before); })
      .def_property_readonly("objects_after", [](const pusher::EpisodePush& e) { return BinaryImage(e.objects_after); });
}

void BindPlanner(py::module_& m) {
  py::enum_<hybrid::Stage>(m, "Stage", "what the hybrid planner's next step() does")
      .value("SOLVE", hybrid::Stage::kSolve)
      .value("PROPOSE", hybrid::Stage::kPropose)
      .value("PUSH", hybrid::Stage::kPush)
      .value("EXECUTE", hybrid::Stage::kExecute)
      .value("DONE", hybrid::Stage::kDone);

  py::class_<HybridPlanner>(m, "HybridPlanner",
                            "the paper's hybrid planner: solve; while unsolvable, push; then execute the plan in "
                            "bullet. SOLVED only when every cube ends on the plate")
      .def(py::init([](const py::object& world, const py::object& pusher, double budget_s, int max_pushes,
                       bool execute, const std::string& execution, unsigned long long seed) {
             hybrid::HybridConfig c;
             c.budget_s = budget_s;
             c.max_pushes = max_pushes;
             c.execute = execute;
             if (!execution.empty()) c.execution = execute::ExecutionModeByName(execution);
             return std::make_unique<HybridPlanner>(EngineOracle(world), EnginePusher(pusher), c, seed);
           }),
           py::arg("world"), py::arg("pusher") = py::none(), py::arg("budget_s") = 20.0, py::arg("max_pushes") = 10,
           py::arg("execute") = true, py::arg("execution") = "", py::arg("seed") = 1,
           // the planner holds the world's oracle and the pusher: they live as long as it
           py::keep_alive<1, 2>(), py::keep_alive<1, 3>(),
           "world: a pushtamp.World; pusher: a pushtamp.Pusher, or None for the solver alone; execution: physical "
           "or kinematic (default: execute.json's mode)")
      .def(
          "initialize",
          [](HybridPlanner& p, const scene::Scene& s) {
            py::gil_scoped_release release;
            return p.initialize(s);
          },
          py::arg("scene"))
      .def(
          "step",
          [](HybridPlanner& p) {
            py::gil_scoped_release release;
            return p.step();
          },
          "one stage: a solve, a proposal, a push, or the plan's execution")
      .def(
          "search",
          [](HybridPlanner& p) {
            py::gil_scoped_release release;
            return p.search();
          },
          "step() until not IN_PROGRESS")
      .def_property_readonly("status", &HybridPlanner::status)
      .def_property_readonly("stage", &HybridPlanner::stage)
      .def_property_readonly("scene", &HybridPlanner::scene)
      .def_property_readonly("true_scene", &HybridPlanner::true_scene)
      .def_property_readonly("observation", [](const HybridPlanner& p) { return BinaryImage(p.observation().objects); },
                             "the current object image, (1, 100, 100) uint8")
      .def_property_readonly("pushes", &HybridPlanner::pushes)
      .def_property_readonly("invalid_pushes", &HybridPlanner::invalid_pushes)
      .def_property_readonly("proposals", &HybridPlanner::proposals)
      .def_property_readonly("chosen", [](const HybridPlanner& p) -> py::object {
        if (!p.chosen()) return py::none();
        return ActionTuple(*p.chosen());
      })
      .def_property_readonly("last_solve", &HybridPlanner::last_solve)
      .def_property_readonly("solves", &HybridPlanner::solves)
      .def_property_readonly("execution", [](const HybridPlanner& p) -> py::object {
        if (!p.execution()) return py::none();
        return py::cast(*p.execution());
      })
      .def_property_readonly("blocks_on_plate", &HybridPlanner::blocks_on_plate)
      .def_property_readonly("elapsed_s", &HybridPlanner::elapsed_s)
      .def_property_readonly("outcome", &HybridPlanner::outcome)
      .def(
          "report", [](const HybridPlanner& p, const std::string& pusher) { return FromJson(hybrid::HybridJson(p, pusher)); },
          py::arg("pusher_name") = "", "what pushtamp hybrid --json prints (dict)");
}

void BindEvaluations(py::module_& m) {
  m.def(
      "evaluate",
      [](const std::string& out_dir, const std::vector<int>& blocks, int scenes, const std::vector<std::string>& methods,
         const std::string& generator, const std::string& policy, double budget_s, int max_pushes,
         unsigned long long seed, int jobs, const std::string& execution, const std::string& observe) {
        hybrid::EvaluateOptions o;
        o.out_dir = out_dir;
        o.blocks = blocks;
        o.scenes = scenes;
        o.methods = methods;
        o.generator = generator;
        o.policy = policy;
        o.budget_s = budget_s;
        o.max_pushes = max_pushes;
        o.seed = seed;
        o.jobs = jobs;
        o.execution = execution;
        o.observe = observe;
        o.progress = false;
        nlohmann::json summary;
        {
          py::gil_scoped_release release;
          summary = hybrid::Evaluate(o);
        }
        return FromJson(summary);
      },
      py::arg("out_dir"), py::arg("blocks") = std::vector<int>{5}, py::arg("scenes") = 1,
      py::arg("methods") = std::vector<std::string>{"solver", "learned", "random", "heuristic"},
      py::arg("generator") = "uniform", py::arg("policy") = "", py::arg("budget_s") = 20.0, py::arg("max_pushes") = 10,
      py::arg("seed") = 0, py::arg("jobs") = 1, py::arg("execution") = "", py::arg("observe") = "truth",
      "pushtamp evaluate (fig. 9): every method on the same scenes; results.csv and summary.json in out_dir (a "
      "rerun resumes); returns the summary. jobs > 1 forks worker processes: only before this process made a "
      "World or a policy");
  m.def(
      "evaluate_pusher",
      [](const std::string& kind, const std::string& policy, const std::string& generator, int blocks, int scenes,
         unsigned long long seed, int max_pushes, int jobs, const std::string& out_dir) {
        pusher::EvaluationOptions o;
        o.pusher.kind = kind;
        o.pusher.policy = policy;
        o.generator = generator;
        o.blocks = blocks;
        o.scenes = scenes;
        o.seed = seed;
        o.max_pushes = max_pushes;
        o.jobs = jobs;
        o.out_dir = out_dir;
        o.progress = false;
        nlohmann::json summary;
        {
          py::gil_scoped_release release;
          summary = pusher::EvaluatePusher(o);
        }
        return FromJson(summary);
      },
      py::arg("pusher") = "learned", py::arg("policy") = "", py::arg("generator") = "interlock", py::arg("blocks") = 5,
      py::arg("scenes") = 1, py::arg("seed") = 1000000, py::arg("max_pushes") = 10, py::arg("jobs") = 1,
      py::arg("out_dir") = "", "pushtamp eval-pusher: one pusher on fresh unsolvable scenes; returns the summary");
}

}  // namespace

void BindHybrid(py::module_& m) {
  BindEpisodePush(m);
  BindPlanner(m);
  BindEvaluations(m);
}

}  // namespace pushtamp::python
