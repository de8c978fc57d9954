// pushtamp hybrid: the hybrid planner on one scene (solve, push until solvable, execute in bullet)
#include <cmath>
#include <cstdio>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/hybrid/hybrid_world.h"
#include "engine/hybrid/report.h"
#include "engine/record/hybrid_recording.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::app {

namespace {

struct HybridArgs {
  std::string scene, pusher = "learned", policy, out, record, execution, observe = "truth";
  double budget_s = 20.0;
  int max_pushes = 10;
  unsigned long long seed = 1;
  bool sample = false, json = false;
};

void Run(const HybridArgs& a) {
  const scene::Scene scene = scene::LoadScene(a.scene);
  pusher::PusherOptions options;
  options.kind = a.pusher;
  options.policy = a.policy;
  options.sample = a.sample;
  std::unique_ptr<pusher::Pusher> pusher =
      a.pusher == "none" ? nullptr : pusher::MakePusher(options, pusher::PusherGeometry::Default());
  hybrid::HybridWorld world = hybrid::HybridWorld::Observing(a.observe);
  hybrid::HybridConfig config;
  config.budget_s = a.budget_s;
  config.max_pushes = a.max_pushes;
  if (!a.execution.empty()) config.execution = execute::ExecutionModeByName(a.execution);
  hybrid::HybridPlanner planner(*world.oracle, pusher.get(), config, a.seed);
  // --observe depth: plan on the scene estimated from noisy depth renders (noise seeded by --seed)
  std::unique_ptr<hybrid::DepthEstimator> estimator;
  if (a.observe == "depth") estimator = std::make_unique<hybrid::DepthEstimator>(*world.oracle, a.seed);
  planner.set_estimator(estimator.get());
  StepStatus status = planner.initialize(scene);
  const cv::Mat start = planner.observation().objects.clone();
  if (a.record.empty()) {
    planner.search();
  } else {
    // each push and the execution recorded as the planner steps (observations through the oracle)
    teleop::Teleop t(*world.model, scene);
    record::ActionContext context;
    record::Recorder recorder(a.record, t, context,
                              [&](const scene::Scene& s) { return world.oracle->Observe(s); });
    record::HybridRecording recording(recorder);
    while (status == StepStatus::IN_PROGRESS) {
      status = planner.step();
      recording.AfterStep(planner);
    }
    recorder.Close();
  }
  nlohmann::json r = hybrid::HybridJson(planner, a.pusher);
  r["scene"] = a.scene;
  if (!a.record.empty()) r["record"] = a.record;
  if (!a.out.empty()) r["files"] = hybrid::WriteHybridFiles(a.out, planner, *world.oracle, start, a.scene + ": " + a.pusher);
  PrintResult(a.json, r, [&] {
    std::printf("%s: %s after %d push(es) (%d invalid), %d of %d cubes on the plate, %.2f s: %s\n", a.scene.c_str(),
                r["success"].get<bool>() ? "SUCCESS" : "NO SUCCESS", r["pushes"].get<int>(), r["invalid_pushes"].get<int>(),
                r["blocks_on_plate"].get<int>(), r["blocks"].get<int>(), r["seconds"].get<double>(), planner.outcome().c_str());
    if (estimator) {
      std::printf("observed from depth: %d estimate(s), largest pose error %.2f mm, %.2f deg\n", planner.estimates(),
                  1000.0 * planner.pose_errors().max_position_error_m, planner.pose_errors().max_rotation_error_rad * 180.0 / M_PI);
    }
    if (!a.out.empty()) std::printf("contact sheet: %s\n", r["files"]["contact_sheet"].get<std::string>().c_str());
  });
  if (!r["success"].get<bool>()) throw ExitStatus{1};
}

}  // namespace

void RegisterHybridCommand(CLI::App& app) {
  auto args = std::make_shared<HybridArgs>();
  CLI::App* cmd = app.add_subcommand("hybrid", "the hybrid planner on one scene: push until solvable, then pick and place in bullet");
  cmd->add_option("scene", args->scene, "scene json")->required();
  cmd->add_option("--pusher", args->pusher, "learned (default), random, heuristic, or none (the solver alone)")
      ->check(CLI::IsMember({"learned", "random", "heuristic", "none"}));
  cmd->add_option("--policy", args->policy, "policy file for the learned pusher (default assets/models/pusher-5cubes.pt)");
  cmd->add_flag("--sample", args->sample, "learned: draw each push from the policy");
  cmd->add_option("--budget", args->budget_s, "seconds for everything (solves, pushes, execution)")->check(CLI::PositiveNumber);
  cmd->add_option("--max-pushes", args->max_pushes, "most pushes")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "seed of the pusher's draws (and of the depth noise)");
  cmd->add_option("--observe", args->observe,
                  "truth (default: plan on the true scene) or depth (plan on the scene estimated from noisy depth renders; "
                  "pushes and the execution run in the true scene)")
      ->check(CLI::IsMember({"truth", "depth"}));
  cmd->add_option("--out", args->out, "write push images, the final scene and a contact sheet here");
  cmd->add_option("--record", args->record, "record the run's pushes and execution to this ros bag (pushtamp replay reads it)");
  cmd->add_option("--execution", args->execution, "physical or kinematic (default: assets/config/execute.json's mode)")
      ->check(CLI::IsMember({"physical", "kinematic"}));
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
