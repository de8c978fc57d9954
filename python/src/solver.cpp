// the tamp solver: the step status, a solve's verdict, plan and statistics, the plan's execution
#include "engine/common/step_status.h"
#include "engine/motion/motion_config.h"
#include "engine/tamp/execution.h"
#include "engine/tamp/solver.h"
#include "python/src/bindings.h"

namespace pushtamp::python {

namespace {

std::string PlanText(const tamp::SolveResult& r) {
  std::string text;
  for (const std::string& step : r.pddl_plan) text += step + "\n";
  return text;
}

py::list Steps(const tamp::SolveResult& r) {
  py::list out;
  for (const tamp::PlanStep& s : r.steps) {
    py::dict d;
    d["action"] = s.action;
    d["block"] = s.block;
    d["X_WB"] = Pose4x4(s.X_WB);
    d["X_TB"] = Pose4x4(s.X_TB);
    d["finger_m"] = s.finger_m;
    d["q_above_rad"] = Vector(s.q_above.data(), static_cast<size_t>(s.q_above.size()));
    out.append(d);
  }
  return out;
}

tamp::Solver MakeSolver(const std::string& config, bool reference) {
  if (config.empty() && !reference) return tamp::Solver();
  const tamp::Solver defaults;
  return tamp::Solver(defaults.model(), tamp::BinPickingFiles::LoadDefault(),
                      reference ? tamp::ReferenceTampConfig() : tamp::LoadTampConfig(config),
                      motion::DefaultMotionConfig());
}

}  // namespace

void BindSolver(py::module_& m) {
  py::enum_<StepStatus>(m, "StepStatus", "what one step() of a stepping algorithm reports")
      .value("IN_PROGRESS", StepStatus::IN_PROGRESS)
      .value("SOLVED", StepStatus::SOLVED)
      .value("FAILED", StepStatus::FAILED)
      .value("TIMEOUT", StepStatus::TIMEOUT);

  py::class_<tamp::SolveResult>(m, "SolveResult", "a solve's verdict, plan and statistics")
      .def_readonly("status", &tamp::SolveResult::status)
      .def_property_readonly("solved", &tamp::SolveResult::solved)
      .def_readonly("plan", &tamp::SolveResult::pddl_plan, "the plan's actions over object names")
      .def_property_readonly("plan_text", &PlanText, "the plan, one action a line")
      .def_property_readonly("steps", &Steps, "every pick and place: block, poses, grasp, the configuration above")
      .def_property_readonly("stats", [](const tamp::SolveResult& r) { return FromJson(tamp::StatsJson(r.stats)); },
                             "searches, stream calls, work and seconds (dict)")
      .def_property_readonly("algorithm", [](const tamp::SolveResult& r) { return std::string(ToString(r.algorithm)); })
      .def(
          "to_json", [](const tamp::SolveResult& r, bool with_paths) { return tamp::ToJson(r, with_paths).dump(1); },
          py::arg("with_paths") = false, "what pushtamp solve --json prints (with the joint paths when asked)")
      .def("__repr__", [](const tamp::SolveResult& r) {
        return std::string("SolveResult(") + ToString(r.status) + ", " + std::to_string(r.pddl_plan.size()) +
               " actions)";
      });

  py::class_<tamp::ExecutionResult>(m, "ExecutionResult", "a plan run in bullet")
      .def_property_readonly("succeeded", &tamp::ExecutionResult::succeeded,
                             "every cube on the plate, no failure and no problem")
      .def_property_readonly("status", &tamp::ExecutionResult::status)
      .def_readonly("blocks_on_plate", &tamp::ExecutionResult::blocks_on_plate)
      .def_readonly("collisions", &tamp::ExecutionResult::collisions)
      .def_readonly("problems", &tamp::ExecutionResult::problems)
      .def_readonly("simulated_s", &tamp::ExecutionResult::simulated_s)
      .def_readonly("scene_after", &tamp::ExecutionResult::scene_after);

  py::class_<tamp::Solver>(m, "Solver", "the bin-picking tamp solver (loads the robot, the pddl files, tamp.json and motion.json)")
      .def(py::init(&MakeSolver), py::arg("config") = "", py::arg("reference") = false,
           "config: a tamp.json-like file (default assets/config/tamp.json); reference: tamp-reference.json's "
           "richer, slow samplers")
      .def(
          "solve",
          [](const tamp::Solver& s, const scene::Scene& scene, double time_limit_s, const std::string& algorithm,
             double work_limit) {
            const tamp::Algorithm a = algorithm.empty() ? s.default_algorithm() : tamp::AlgorithmByName(algorithm);
            const double limit = time_limit_s > 0 ? time_limit_s : s.config().time_limit_s;
            py::gil_scoped_release release;
            return s.solve(scene, limit, a, work_limit);
          },
          py::arg("scene"), py::arg("time_limit_s") = 0.0, py::arg("algorithm") = "", py::arg("work_limit") = 0.0,
          "time_limit_s 0: tamp.json's; algorithm adaptive or incremental (default tamp.json's); work_limit: a "
          "counted budget of solver work (0: none), the verdict then independent of the machine's load")
      .def_property_readonly("time_limit_s", [](const tamp::Solver& s) { return s.config().time_limit_s; });

  m.def(
      "execute_plan",
      [](const tamp::Solver& solver, const scene::Scene& scene, const tamp::SolveResult& plan, const std::string& mode) {
        execute::ExecuteConfig config = execute::DefaultExecuteConfig();
        if (!mode.empty()) config.mode = execute::ExecutionModeByName(mode);
        py::gil_scoped_release release;
        return tamp::ExecutePlan(solver.model(), scene, plan, motion::DefaultMotionConfig(), config);
      },
      py::arg("solver"), py::arg("scene"), py::arg("plan"), py::arg("mode") = "",
      "runs a solved plan in bullet: physical or kinematic (default: assets/config/execute.json's mode)");
}

}  // namespace pushtamp::python
