// the teleop panel driven by a headless studio script: joint and tool jogs, the gripper, a manual
// push dragged on its grid, a push from the push panel, all recorded with --record; the bag
// replays with every snapshot reproduced
#include <filesystem>
#include <fstream>
#include <string>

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
  // 7 panel actions, the dragged push, the push panel's push
  std::string types;
  for (const auto& a : rec.actions) types += a["action"]["type"].get<std::string>() + " ";
  ASSERT_EQ(rec.actions.size(), 9u) << types << result["log"].dump(1);
  EXPECT_EQ(rec.actions[1]["action"]["type"], "jog_joint");
  EXPECT_EQ(rec.actions[4]["action"]["type"], "jog_tool");
  EXPECT_EQ(rec.actions[7]["action"]["type"], "push");
  EXPECT_EQ(rec.actions[8]["action"]["by"], "studio");
  EXPECT_EQ(rec.actions[8]["action"]["cells"], nlohmann::json({20, 2, 20, 10}));
  for (const auto& a : rec.actions) EXPECT_TRUE(a["ok"].get<bool>()) << a.dump();
  EXPECT_GE(rec.observations, 2);
  pushtamp::record::DefaultActions actions(model);
  const pushtamp::record::ReplayReport r = pushtamp::record::Replay(bag, model, actions.context());
  EXPECT_TRUE(r.reproduced) << r.ToJson().dump();
  EXPECT_EQ(r.steps, 9);
  fs::remove(script);
  fs::remove(bag);
#endif
}

}  // namespace
