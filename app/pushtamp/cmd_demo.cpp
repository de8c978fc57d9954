// pushtamp demo: the main job. the default scene (assets/config/demo.json: a 5-cube interlock),
// settled in physics, solved by the hybrid planner with the shipped pusher, printed stage by
// stage; the contact sheet and the final scene are written. exit 0 only when the simulator shows
// every cube on the plate.
#include <cmath>
#include <cstdio>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/assets.h"
#include "engine/common/json_reader.h"
#include "engine/hybrid/hybrid_world.h"
#include "engine/hybrid/report.h"
#include "engine/scene/demo_config.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/dropped_scene.h"
#include "engine/sim/world.h"

namespace pushtamp::app {

namespace {

struct DemoArgs {
  std::string config, out = "out/demo", pusher = "learned", policy, observe = "truth";
  bool json = false;
};

std::string ActionText(const push::PushAction& a) {
  return "(" + std::to_string(a.sx) + ", " + std::to_string(a.sy) + ") -> (" + std::to_string(a.ex) + ", " +
         std::to_string(a.ey) + ")";
}

void RunDemo(const DemoArgs& a) {
  const std::string config_path = a.config.empty() ? AssetPath("config/demo.json").string() : a.config;
  const scene::DemoConfig config = scene::LoadDemoConfig(config_path);
  const std::string generator = config.generator;
  const int num_blocks = config.blocks;
  const auto seed = static_cast<unsigned long long>(config.seed);
  const double settle_s = config.settle_s;
  const double budget_s = config.budget_s;

  // the default scene, settled
  hybrid::HybridWorld world = hybrid::HybridWorld::Observing(a.observe);
  scene::Scene scene = sim::GenerateScene(generator, num_blocks, seed, scene::DefaultGeneratorConfig());
  {
    sim::World sim(scene, &world.model->tree);
    sim.SetRobotPositions(world.oracle->Home(scene));
    sim.Settle(settle_s);
    sim.ReadBack(scene);
  }
  pusher::PusherOptions options;
  options.kind = a.pusher;
  options.policy = a.policy;
  std::unique_ptr<pusher::Pusher> pusher = pusher::MakePusher(options, pusher::PusherGeometry::Default());
  hybrid::HybridConfig hybrid_config;
  hybrid_config.budget_s = budget_s;
  hybrid::HybridPlanner planner(*world.oracle, pusher.get(), hybrid_config, seed);
  // --observe depth: plan on the scene estimated from noisy depth renders of the true one
  std::unique_ptr<hybrid::DepthEstimator> estimator;
  if (a.observe == "depth") estimator = std::make_unique<hybrid::DepthEstimator>(*world.oracle, seed);
  planner.set_estimator(estimator.get());

  // stepped, each stage printed as it ends (to stderr with --json, so stdout stays one object)
  FILE* log = a.json ? stderr : stdout;
  std::fprintf(log, "pushtamp demo: %s scene, %d cubes, seed %llu, %s pusher, budget %.0f s%s\n", generator.c_str(),
               num_blocks, seed, pusher->name().c_str(), budget_s, estimator ? ", observed from depth" : "");
  planner.initialize(scene);
  const cv::Mat start = planner.observation().objects.clone();
  while (planner.status() == StepStatus::IN_PROGRESS) {
    const hybrid::Stage stage = planner.stage();
    planner.step();
    switch (stage) {
      case hybrid::Stage::kSolve:
        std::fprintf(log, "  solve   #%d: %s in %.3f s\n", planner.solves(), ToString(planner.last_solve().status),
                     planner.last_solve().stats.total_s);
        break;
      case hybrid::Stage::kPropose:
        if (planner.chosen()) {
          std::fprintf(log, "  propose: push %s", ActionText(*planner.chosen()).c_str());
          if (!planner.proposals().empty() && planner.proposals().front().action == *planner.chosen()) {
            std::fprintf(log, " (p = %.3f)", planner.proposals().front().probability);
          }
          std::fprintf(log, "\n");
        }
        break;
      case hybrid::Stage::kPush: {
        const pusher::EpisodePush& p = planner.pushes().back();
        std::fprintf(log, "  push    #%zu: %s%s%s\n", planner.pushes().size(), p.valid ? "valid" : "invalid: ",
                     p.valid ? "" : p.reason.c_str(), p.scene_reset ? " (scene put back)" : "");
        break;
      }
      case hybrid::Stage::kExecute:
        std::fprintf(log, "  execute: %zu pick/place steps in bullet, %d of %zu cubes on the plate, %d colliding samples\n",
                     planner.last_solve().steps.size(), planner.blocks_on_plate(), planner.scene().blocks.size(),
                     planner.execution() ? planner.execution()->collisions : 0);
        break;
      case hybrid::Stage::kDone: break;
    }
  }
  nlohmann::json r = hybrid::HybridJson(planner, pusher->name());
  r["scene"] = {{"generator", generator}, {"blocks", num_blocks}, {"seed", seed}};
  if (!a.out.empty()) {
    r["files"] = hybrid::WriteHybridFiles(a.out, planner, *world.oracle, start,
                                          "pushtamp demo: " + generator + " " + std::to_string(num_blocks) + " cubes, " +
                                              pusher->name() + " pusher");
  }
  PrintResult(a.json, r, [&] {
    std::printf("%s: %s (%d push(es), %d invalid, %d of %d cubes on the plate, %.2f s)\n",
                r["success"].get<bool>() ? "SUCCESS" : "FAILED", planner.outcome().c_str(), r["pushes"].get<int>(),
                r["invalid_pushes"].get<int>(), r["blocks_on_plate"].get<int>(), r["blocks"].get<int>(),
                r["seconds"].get<double>());
    if (estimator) {
      std::printf("observed from depth: %d estimate(s), largest pose error %.2f mm, %.2f deg\n", planner.estimates(),
                  1000.0 * planner.pose_errors().max_position_error_m, planner.pose_errors().max_rotation_error_rad * 180.0 / M_PI);
    }
    if (!a.out.empty()) std::printf("contact sheet: %s\n", r["files"]["contact_sheet"].get<std::string>().c_str());
  });
  if (!r["success"].get<bool>()) throw ExitStatus{1};
}

}  // namespace

void RegisterDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "the main job: the hybrid planner on the default scene (assets/config/demo.json)");
  cmd->add_option("--config", args->config, "demo settings json");
  cmd->add_option("--pusher", args->pusher, "learned (default, the shipped model), random or heuristic")
      ->check(CLI::IsMember({"learned", "random", "heuristic"}));
  cmd->add_option("--policy", args->policy, "policy file for the learned pusher");
  cmd->add_option("--observe", args->observe,
                  "truth (default) or depth (plan on the scene estimated from noisy depth renders; pushes and the "
                  "execution run in the true scene)")
      ->check(CLI::IsMember({"truth", "depth"}));
  cmd->add_option("--out", args->out, "contact sheet, push images and final scene (default out/demo; \"\" = none)");
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { RunDemo(*args); });
}

}  // namespace pushtamp::app
