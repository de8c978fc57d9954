// pushtamp solve: the tamp solver on a scene file; prints the verdict, the plan and statistics
#include <cstdio>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/scene/scene_json.h"
#include "engine/tamp/execution.h"
#include "engine/tamp/solver.h"

namespace pushtamp::app {

namespace {

struct SolveArgs {
  std::string scene;
  double time_limit_s = 0;  // 0: tamp.json's
  std::string algorithm;    // "": tamp.json's
  std::string plan_out;
  bool execute = false;
  bool reference = false;
  std::string config;  // a tamp json (e.g. assets/config/tamp-authors.json)
  bool json = false;
};

void Run(const SolveArgs& a) {
  const scene::Scene s = scene::LoadScene(a.scene);
  if (a.reference && !a.config.empty()) throw Error("solve: give --reference or --config, not both");
  const tamp::Solver default_solver;
  // the reference solver: the same solver with tamp-reference.json's richer samplers (slow); or
  // the settings of a file
  const bool other = a.reference || !a.config.empty();
  const tamp::Solver solver =
      other ? tamp::Solver(default_solver.model(), tamp::BinPickingFiles::LoadDefault(),
                           a.reference ? tamp::ReferenceTampConfig() : tamp::LoadTampConfig(a.config), motion::DefaultMotionConfig())
            : default_solver;
  const tamp::Algorithm algorithm = a.algorithm.empty() ? solver.default_algorithm() : tamp::AlgorithmByName(a.algorithm);
  const double limit = a.time_limit_s > 0 ? a.time_limit_s : solver.config().time_limit_s;
  const tamp::SolveResult r = solver.solve(s, limit, algorithm);
  nlohmann::json result = tamp::ToJson(r, false);
  result["scene"] = a.scene;
  result["time_limit_s"] = limit;
  result["config"] = a.reference ? "tamp-reference.json" : a.config.empty() ? "tamp.json" : a.config;
  if (!a.plan_out.empty() && r.solved()) {
    WriteTextFileAtomic(a.plan_out, tamp::ToJson(r, true).dump(1) + "\n");
    result["plan_written_to"] = a.plan_out;
  }
  if (a.execute && r.solved()) {
    const tamp::ExecutionResult e = tamp::ExecutePlan(solver.model(), s, r, motion::DefaultMotionConfig());
    result["execution"] = {{"succeeded", e.succeeded()}, {"blocks_on_plate", e.blocks_on_plate},
                           {"collisions", e.collisions}, {"problems", e.problems}};
  }
  PrintResult(a.json, result, [&] {
    std::printf("%s (%s, %.3f s, %d searches, %d stream calls)\n", tamp::ToString(r.status), tamp::ToString(algorithm),
                r.stats.total_s, r.stats.searches, r.stats.stream_calls);
    for (const std::string& step : r.pddl_plan) std::printf("  %s\n", step.c_str());
    for (const std::string& note : r.notes) std::printf("  note: %s\n", note.c_str());
    if (result.contains("execution")) {
      std::printf("executed in bullet: %s, %d blocks on the plate, %d colliding samples\n",
                  result["execution"]["succeeded"].get<bool>() ? "succeeded" : "FAILED",
                  result["execution"]["blocks_on_plate"].get<int>(), result["execution"]["collisions"].get<int>());
      for (const auto& p : result["execution"]["problems"]) std::printf("  problem: %s\n", p.get<std::string>().c_str());
    }
    if (result.contains("plan_written_to")) std::printf("plan written to %s\n", a.plan_out.c_str());
  });
  // 1: unsolvable (every sampler exhausted), 2: time limit reached, 3: solved, but the plan's
  // execution in bullet (--execute) did not succeed
  if (r.status == tamp::Status::FAILED) throw ExitStatus{1};
  if (r.status == tamp::Status::TIMEOUT) throw ExitStatus{2};
  if (result.contains("execution") && !result["execution"]["succeeded"].get<bool>()) throw ExitStatus{3};
}

}  // namespace

void RegisterSolveCommand(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand("solve", "plan the pick and place of every block onto the plate (tamp)");
  cmd->add_option("scene", args->scene, "scene json")->required()->check(CLI::ExistingFile);
  cmd->add_option("--time-limit", args->time_limit_s, "seconds (default: assets/config/tamp.json)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--algorithm", args->algorithm, "adaptive or incremental (default: tamp.json)")
      ->check(CLI::IsMember({"adaptive", "incremental"}));
  cmd->add_option("--plan-out", args->plan_out, "write the plan with its trajectories as json");
  cmd->add_flag("--execute", args->execute, "execute the plan in bullet and report where the blocks end");
  cmd->add_flag("--reference", args->reference,
                "the reference solver (assets/config/tamp-reference.json: richer samplers, slow)");
  cmd->add_option("--config", args->config, "the solver's settings from this file (e.g. assets/config/tamp-authors.json)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
