// pushtamp demo: the main job on the default scene. for now: generate it, settle it in
// physics, check the robot at its start, reach above every block with ik, and ask the tamp
// solver whether the settled scene can be picked clean (the pusher joins when it is trained).
#include <cmath>
#include <cstdio>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/assets.h"
#include "engine/common/json_reader.h"
#include "engine/common/rotation.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/scene_json.h"
#include "engine/sim/world.h"
#include "engine/tamp/solver.h"

namespace pushtamp::app {

namespace {

struct DemoArgs {
  std::string config;
  std::string out;
  bool json = false;
};

void RunDemo(const DemoArgs& a) {
  const std::string config_path = a.config.empty() ? AssetPath("config/demo.json").string() : a.config;
  const nlohmann::json config_json = ParseJsonFile(config_path);
  const JsonReader config(config_json, "", config_path);
  const std::string generator = config.String("generator");
  const int num_blocks = static_cast<int>(config.Integer("blocks"));
  const auto seed = static_cast<unsigned long long>(config.Integer("seed"));
  const double settle_s = config.Positive("settle_s");
  const double approach_m = config.Positive("approach_height_m");

  // the default scene, settled
  scene::Scene scene = scene::Generate(generator, num_blocks, seed, scene::DefaultGeneratorConfig());
  const scene::Scene before = scene;
  const robot::RobotModel model = robot::RobotModel::LoadDefault();
  sim::World world(scene, &model.tree);
  const Eigen::VectorXd q_start = model.FullPositions(
      Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7), scene.robot.finger_m);
  world.SetRobotPositions(q_start);
  const std::vector<sim::Contact> penetrations = world.Contacts(-0.001);
  const sim::SettleResult settle = world.Settle(settle_s);
  world.ReadBack(scene);

  // how far each block moved while settling
  nlohmann::json blocks = nlohmann::json::array();
  double max_move_m = 0.0;
  for (size_t i = 0; i < scene.blocks.size(); ++i) {
    const double moved = (scene.blocks[i].p_WB - before.blocks[i].p_WB).norm();
    max_move_m = std::max(max_move_m, moved);
    blocks.push_back({{"name", scene.blocks[i].name},
                      {"p_m", {scene.blocks[i].p_WB.x(), scene.blocks[i].p_WB.y(), scene.blocks[i].p_WB.z()}},
                      {"moved_m", moved}});
  }
  const std::vector<sim::Contact> robot_contacts = world.RobotContactsAt(q_start);

  // ik to a top-down pose above every block
  const robot::InverseKinematics ik(model.tree, model.base_link, model.tool_link);
  int reached = 0;
  for (size_t i = 0; i < scene.blocks.size(); ++i) {
    const scene::Box& b = scene.blocks[i];
    const Eigen::Vector3d p = b.p_WB + Eigen::Vector3d(0, 0, b.size_m.z() / 2 + approach_m);
    robot::IkOptions options;
    options.seed = i;
    const robot::IkResult r = ik.Solve(TopDownPose(p, YawOf(b.q_WB.toRotationMatrix())), q_start, options);
    blocks[i]["approach_ik"] = r.success;
    reached += r.success ? 1 : 0;
  }

  // the solver's verdict on the settled scene
  const tamp::Solver solver;
  const tamp::SolveResult solve = solver.solve(scene, solver.config().time_limit_s);

  if (!a.out.empty()) scene::SaveScene(scene, a.out);
  const Eigen::Isometry3d X_WT = model.ToolPose(q_start);
  const nlohmann::json result = {
      {"scene", {{"generator", generator}, {"blocks", num_blocks}, {"seed", seed}}},
      {"initial_penetrations_over_1mm", penetrations.size()},
      {"settle", {{"simulated_s", settle.simulated_s}, {"settled", settle.settled}, {"max_speed_mps", settle.max_speed_mps}}},
      {"max_block_move_m", max_move_m},
      {"blocks", blocks},
      {"robot_start_contacts", robot_contacts.size()},
      {"tool_start_p_m", {X_WT.translation().x(), X_WT.translation().y(), X_WT.translation().z()}},
      {"approach_ik_reached", reached},
      {"solver", {{"status", tamp::ToString(solve.status)}, {"algorithm", tamp::ToString(solve.algorithm)},
                  {"plan", solve.pddl_plan}, {"seconds", solve.stats.total_s}}},
      {"written_to", a.out},
  };
  PrintResult(a.json, result, [&] {
    std::printf("pushtamp demo: %s scene, %d blocks, seed %llu\n", generator.c_str(), num_blocks, seed);
    std::printf("  interpenetrations > 1 mm before settling: %zu\n", penetrations.size());
    std::printf("  settled: %s after %.3f s simulated (fastest body %.2e m/s)\n", settle.settled ? "yes" : "NO",
                settle.simulated_s, settle.max_speed_mps);
    std::printf("  largest block displacement while settling: %.3f mm\n", max_move_m * 1e3);
    for (const auto& b : blocks) {
      std::printf("  %-8s at (%.4f, %.4f, %.4f)  moved %.3f mm  approach ik %s\n", b["name"].get<std::string>().c_str(),
                  b["p_m"][0].get<double>(), b["p_m"][1].get<double>(), b["p_m"][2].get<double>(),
                  b["moved_m"].get<double>() * 1e3, b["approach_ik"].get<bool>() ? "ok" : "FAILED");
    }
    std::printf("  robot at start: tool at (%.3f, %.3f, %.3f), %zu contact(s) with the world\n", X_WT.translation().x(),
                X_WT.translation().y(), X_WT.translation().z(), robot_contacts.size());
    std::printf("  top-down approach %.2f m above each block: %d of %zu reachable\n", approach_m, reached,
                scene.blocks.size());
    std::printf("  tamp solver (%s): %s in %.3f s", tamp::ToString(solve.algorithm), tamp::ToString(solve.status),
                solve.stats.total_s);
    if (solve.solved()) {
      std::printf(", %zu actions:\n", solve.pddl_plan.size());
      for (const std::string& step : solve.pddl_plan) std::printf("    %s\n", step.c_str());
    } else {
      std::printf(": no collision-free pick order for this scene; it needs a push first\n");
    }
    if (!a.out.empty()) std::printf("  settled scene written to %s\n", a.out.c_str());
    std::printf("(the trained pusher and the hybrid loop join this command when they land)\n");
  });
  if (!settle.settled || !penetrations.empty()) throw ExitStatus{1};
}

}  // namespace

void RegisterDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "the main job on the default scene (assets/config/demo.json)");
  cmd->add_option("--config", args->config, "demo settings json");
  cmd->add_option("--out", args->out, "write the settled scene here");
  cmd->add_flag("--json", args->json, "print the result as one json object");
  cmd->callback([args] { RunDemo(*args); });
}

}  // namespace pushtamp::app
