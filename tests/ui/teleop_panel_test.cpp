// the teleop panel driven by a headless studio script: joint and tool jogs, the gripper, a manual
// push dragged on its grid, a push from the push panel and its undo, all recorded with --record;
// the bag replays with every snapshot reproduced
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/record/default_actions.h"
#include "engine/record/replay.h"
#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;

const std::string kScene = std::string(PUSHTAMP_TEST_DATA_DIR) + "/data/scene.json";

nlohmann::json Click(const std::string& widget) { return {{"do", "click"}, {"widget", widget}}; }

TEST(TeleopPanel, AScriptedSessionIsRecordedAndReplays) {
#ifndef PUSHTAMP_STUDIO_PATH
  FAIL() << "pushtamp-studio not built";
#else
  const fs::path dir = pushtamp::testing_support::TestTempDir();
  const fs::path script = dir / "pushtamp_teleop_panel.json", bag = dir / "pushtamp_teleop_panel.bag";
  nlohmann::json steps = nlohmann::json::array();
  steps.push_back({{"do", "show_panel"}, {"title", "Teleop"}});
  steps.push_back(Click("teleop.open"));
  steps.push_back(Click("teleop.joint1.plus"));
  steps.push_back(Click("teleop.joint4.minus"));
  steps.push_back(Click("teleop.tool.z-"));
  steps.push_back(Click("teleop.tool.x+"));
  steps.push_back(Click("teleop.tool.yaw+"));
  steps.push_back(Click("teleop.close"));
  // a manual push dragged across the teleop grid, left to right through the cubes' row
  steps.push_back({{"do", "drag"}, {"widget", "teleop.grid"}, {"from", {0.15, 0.5}}, {"to", {0.5, 0.5}}});
  // a push from the push panel, recorded as the studio's
  steps.push_back({{"do", "show_panel"}, {"title", "Push grid"}});
  steps.push_back({{"do", "click_cell"}, {"cell", {20, 2}}});
  steps.push_back({{"do", "click_cell"}, {"cell", {20, 10}}});
  steps.push_back({{"do", "execute_push"}});
  // undone: recorded as a new state, not as a push
  steps.push_back({{"do", "undo_push"}});
  steps.push_back({{"do", "show_panel"}, {"title", "Teleop"}});
  steps.push_back({{"do", "screenshot"}, {"path", (dir / "pushtamp_teleop_panel.png").string()}});
  std::ofstream(script) << nlohmann::json{{"steps", steps}}.dump(2);
  const auto run = pushtamp::testing_support::RunShell(std::string(PUSHTAMP_STUDIO_PATH) + " --headless --scene " + kScene +
                                                       " --script " + script.string() + " --record " + bag.string() +
                                                       " --json");
  ASSERT_EQ(run.exit_code(), 0) << run.output;
  const nlohmann::json result = nlohmann::json::parse(run.output.substr(run.output.rfind("\n{") + 1));
  EXPECT_EQ(result["log_errors"], 0) << result["log"].dump(1);
  ASSERT_TRUE(fs::exists(bag)) << result["log"].dump(1);
  const pushtamp::robot::RobotModel model = pushtamp::robot::RobotModel::LoadDefault();
  const pushtamp::record::Recording rec = pushtamp::record::ReadRecording(bag, model);
  // 7 panel actions, the dragged push, the push panel's push, its undo
  std::string types;
  for (const auto& a : rec.actions) types += a["action"]["type"].get<std::string>() + " ";
  ASSERT_EQ(rec.actions.size(), 10u) << types << result["log"].dump(1);
  EXPECT_EQ(rec.actions[1]["action"]["type"], "jog_joint");
  EXPECT_EQ(rec.actions[4]["action"]["type"], "jog_tool");
  EXPECT_EQ(rec.actions[7]["action"]["type"], "push");
  EXPECT_EQ(rec.actions[8]["action"]["by"], "studio");
  EXPECT_EQ(rec.actions[8]["action"]["cells"], nlohmann::json({20, 2, 20, 10}));
  EXPECT_EQ(rec.actions[9]["action"]["type"], "set_state");
  for (const auto& a : rec.actions) EXPECT_TRUE(a["ok"].get<bool>()) << a.dump();
  EXPECT_GE(rec.observations, 2);
  pushtamp::record::DefaultActions actions(model);
  const pushtamp::record::ReplayReport r = pushtamp::record::Replay(bag, model, actions.context());
  EXPECT_TRUE(r.reproduced) << r.ToJson().dump();
  EXPECT_EQ(r.steps, 10);
  fs::remove(script);
  fs::remove(bag);
#endif
}

// the test scene with one cube at (0.5, 0) and the robot starting top-down 6 cm above its centre
fs::path OneCubeUnderTheHand(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream(kScene));
  nlohmann::json cube = j["blocks"][0];
  cube["pose"] = {{"p_m", {0.5, 0.0, 0.025}}, {"q_wxyz", {1, 0, 0, 0}}};
  j["blocks"] = nlohmann::json::array({cube});
  // ik of the tool at (0.5, 0, 0.085) pointing down (pushtamp ik --pose 0.5,0,0.085,3.14159265,0,0)
  j["robot"]["q_start_rad"] = {-0.0492061, 0.3108773, 0.0451164, -2.3951702, -0.0326734, 2.7055471, 0.8087656};
  j["robot"]["finger_m"] = 0.04;
  const fs::path p = dir / "pushtamp_teleop_one_cube.json";
  std::ofstream(p) << j.dump(2);
  return p;
}

TEST(TeleopPanel, GraspLiftAndReleaseThroughTheButtons) {
#ifndef PUSHTAMP_STUDIO_PATH
  FAIL() << "pushtamp-studio not built";
#else
  const fs::path dir = pushtamp::testing_support::TestTempDir();
  const fs::path scene = OneCubeUnderTheHand(dir);
  const fs::path script = dir / "pushtamp_teleop_grasp.json", bag = dir / "pushtamp_teleop_grasp.bag";
  nlohmann::json steps = nlohmann::json::array();
  steps.push_back({{"do", "show_panel"}, {"title", "Teleop"}});
  steps.push_back(Click("teleop.grasp"));  // nothing between the fingers yet: the button is disabled
  std::ofstream(script) << nlohmann::json{{"steps", steps}}.dump(2);
  const std::string studio = std::string(PUSHTAMP_STUDIO_PATH) + " --headless --scene " + scene.string() + " --script ";
  auto refused = pushtamp::testing_support::RunShell(studio + script.string() + " --record " + bag.string());
  EXPECT_EQ(refused.exit_code(), 1) << refused.output;
  EXPECT_NE(refused.output.find("'teleop.grasp' is disabled"), std::string::npos) << refused.output;
  steps = nlohmann::json::array();
  steps.push_back({{"do", "show_panel"}, {"title", "Teleop"}});
  for (int k = 0; k < 6; ++k) steps.push_back(Click("teleop.tool.z-"));  // 1 cm each: down to the cube's centre
  steps.push_back(Click("teleop.grasp"));
  for (int k = 0; k < 3; ++k) steps.push_back(Click("teleop.tool.z+"));
  steps.push_back(Click("teleop.release"));
  std::ofstream(script) << nlohmann::json{{"steps", steps}}.dump(2);
  const auto run = pushtamp::testing_support::RunShell(studio + script.string() + " --record " + bag.string() + " --json");
  ASSERT_EQ(run.exit_code(), 0) << run.output;
  const pushtamp::robot::RobotModel model = pushtamp::robot::RobotModel::LoadDefault();
  const pushtamp::record::Recording rec = pushtamp::record::ReadRecording(bag, model);
  ASSERT_EQ(rec.actions.size(), 11u);
  EXPECT_EQ(rec.actions[6]["action"]["type"], "grasp");
  for (const auto& a : rec.actions) EXPECT_TRUE(a["ok"].get<bool>()) << a.dump();
  // held and lifted 3 cm in the hand, then down on the floor again after the release
  ASSERT_TRUE(rec.snapshots[9].held);
  EXPECT_EQ(rec.snapshots[9].held->block, rec.start.scene.blocks[0].name);
  EXPECT_NEAR(rec.snapshots[9].scene.blocks[0].p_WB.z(), 0.055, 2e-3);
  EXPECT_FALSE(rec.snapshots[10].held);
  EXPECT_NEAR(rec.snapshots[10].scene.blocks[0].p_WB.z(), 0.025, 2e-3);
  pushtamp::record::DefaultActions actions(model);
  EXPECT_TRUE(pushtamp::record::Replay(bag, model, actions.context()).reproduced);
  for (const auto& p : {scene, script, bag}) fs::remove(p);
#endif
}

// a scripted gamepad (the `gamepad` step sets what the windowed host polls from glfw each frame):
// the right stick lowers the hand onto the cube, A grasps it, the stick lifts it, B releases it;
// the d-pad picks joint 2 and the right trigger jogs it. no physical gamepad is involved.
TEST(TeleopPanel, AGamepadJogsGraspsAndReleases) {
#ifndef PUSHTAMP_STUDIO_PATH
  FAIL() << "pushtamp-studio not built";
#else
  const fs::path dir = pushtamp::testing_support::TestTempDir();
  const fs::path scene = OneCubeUnderTheHand(dir);
  const fs::path script = dir / "pushtamp_teleop_gamepad.json", bag = dir / "pushtamp_teleop_gamepad.bag";
  // axes: left x, left y, right x, right y, left trigger, right trigger (triggers rest at -1)
  auto pad = [](std::vector<double> axes, std::vector<std::string> pressed, int count) {
    return nlohmann::json{{"do", "gamepad"}, {"axes", axes}, {"pressed", pressed}, {"count", count}};
  };
  nlohmann::json steps = nlohmann::json::array();
  steps.push_back({{"do", "show_panel"}, {"title", "Teleop"}});
  steps.push_back(pad({0.1, -0.15, 0.1, 0.19, -1, -1}, {}, 5));  // inside the dead zone: nothing
  steps.push_back(pad({0, 0, 0, 1, -1, -1}, {}, 24));            // right stick down: 2.5 mm a frame, 6 cm
  steps.push_back(pad({0, 0, 0, 0, -1, -1}, {"a"}, 3));          // held 3 frames: one grasp
  steps.push_back(pad({0, 0, 0, -1, -1, -1}, {}, 12));           // up 3 cm with the cube
  steps.push_back(pad({0, 0, 0, 0, -1, -1}, {"b"}, 1));
  steps.push_back(pad({0, 0, 0, 0, -1, -1}, {"dpad_right"}, 1));  // joint 1 -> 2
  steps.push_back(pad({0, 0, 0, 0, -1, 1}, {}, 2));               // right trigger: joint 2 +
  std::ofstream(script) << nlohmann::json{{"steps", steps}}.dump(2);
  const auto run = pushtamp::testing_support::RunShell(std::string(PUSHTAMP_STUDIO_PATH) + " --headless --scene " +
                                                       scene.string() + " --script " + script.string() + " --record " +
                                                       bag.string() + " --json");
  ASSERT_EQ(run.exit_code(), 0) << run.output;
  const pushtamp::robot::RobotModel model = pushtamp::robot::RobotModel::LoadDefault();
  const pushtamp::record::Recording rec = pushtamp::record::ReadRecording(bag, model);
  std::string types;
  for (const auto& a : rec.actions) types += a["action"]["type"].get<std::string>() + " ";
  ASSERT_EQ(rec.actions.size(), 24u + 1 + 12 + 1 + 2) << types;
  for (int k = 0; k < 24; ++k) {
    EXPECT_EQ(rec.actions[k]["action"]["type"], "jog_tool") << k;
    EXPECT_NEAR(rec.actions[k]["action"]["dp_m"][2].get<double>(), -0.0025, 1e-12) << k;
  }
  EXPECT_EQ(rec.actions[24]["action"]["type"], "grasp");
  EXPECT_EQ(rec.actions[37]["action"]["type"], "release");
  for (int k : {38, 39}) {
    EXPECT_EQ(rec.actions[k]["action"]["type"], "jog_joint") << types;
    EXPECT_EQ(rec.actions[k]["action"]["joint"], 1);
    EXPECT_NEAR(rec.actions[k]["action"]["delta_rad"].get<double>(), 0.5 * M_PI / 180.0, 1e-9);
  }
  for (const auto& a : rec.actions) EXPECT_TRUE(a["ok"].get<bool>()) << a.dump();
  // the tool went down 6 cm as fk says, the cube rode up 3 cm in the hand and was put down
  const double z0 = model.ToolPose(rec.start.q).translation().z();
  EXPECT_NEAR(model.ToolPose(rec.snapshots[23].q).translation().z(), z0 - 0.06, 1e-3);
  ASSERT_TRUE(rec.snapshots[36].held);
  EXPECT_NEAR(rec.snapshots[36].scene.blocks[0].p_WB.z(), 0.055, 2e-3);
  EXPECT_FALSE(rec.snapshots[37].held);
  EXPECT_NEAR(model.ArmPositions(rec.snapshots[39].q)[1] - model.ArmPositions(rec.snapshots[37].q)[1], M_PI / 180.0, 1e-6);
  for (const auto& p : {scene, script, bag}) fs::remove(p);
#endif
}

}  // namespace
