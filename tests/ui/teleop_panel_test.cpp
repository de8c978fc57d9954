// the teleop panel driven by a headless studio script: joint and tool jogs, the gripper, a manual
// push dragged on its grid, a push from the push panel and its undo, all recorded with --record;
// the bag replays with every snapshot reproduced. a dragged push runs as a background job: frames
// go on while it is held on its worker, and it ends as the same push run at once would.
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/record/action.h"
#include "engine/record/default_actions.h"
#include "engine/record/replay.h"
#include "tests/support/test_support.h"
#include "tests/support/worker_gate.h"
#include "tests/ui/ui_test_support.h"
#include "ui/headless.h"
#include "ui/keys.h"
#include "ui/script.h"
#include "ui/studio.h"

namespace {
using pushtamp::ui::ui_tests::kScene;

namespace fs = std::filesystem;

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
  // two half-degree jogs of joint 2: the snapshots hold the joints as measured, which follow the
  // motors' command within their tracking (1.3e-5 rad here)
  EXPECT_NEAR(model.ArmPositions(rec.snapshots[39].q)[1] - model.ArmPositions(rec.snapshots[37].q)[1], M_PI / 180.0, 1e-4);
  for (const auto& p : {scene, script, bag}) fs::remove(p);
#endif
}

// holds the teleop job on its worker until the test opens the gate, so what the ui does
using Gate = pushtamp::testing_support::WorkerGate;

bool SameBlocks(const pushtamp::scene::Scene& a, const pushtamp::scene::Scene& b, double tol) {
  if (a.blocks.size() != b.blocks.size()) return false;
  for (size_t i = 0; i < a.blocks.size(); ++i) {
    if ((a.blocks[i].p_WB - b.blocks[i].p_WB).norm() > tol || a.blocks[i].q_WB.angularDistance(b.blocks[i].q_WB) > tol) {
      return false;
    }
  }
  return true;
}

// an in-process headless studio recording to `bag` from its first frame (as --record), whose
// teleop jobs wait at the gate until the test opens it
struct JobRig {
  pushtamp::ui::StudioConfig config = pushtamp::ui::DefaultStudioConfig();
  pushtamp::ui::HeadlessDriver driver{config.width_px, config.height_px};
  pushtamp::ui::Studio studio{config, kScene};
  std::shared_ptr<Gate> gate = std::make_shared<Gate>();
  // destroyed first: whatever happened, the worker is let go before the studio joins it
  struct OpenAtExit {
    std::shared_ptr<Gate> gate;
    ~OpenAtExit() { gate->Open(); }
  } open_at_exit{gate};

  explicit JobRig(const fs::path& bag) {
    studio.jobs().SetBeforeWork([g = gate](const std::string& name) {
      if (name == "teleop") g->Hold();
    });
    studio.state().record_path = bag.string();
  }
  void Play(const std::string& json) {
    pushtamp::ui::RunScript(pushtamp::ui::ParseScript(nlohmann::json::parse(json), "teleop_job.json"), driver, studio);
  }
  void Frame() { driver.RunFrame(studio); }
  std::optional<pushtamp::ui::WidgetRect> Widget(const std::string& name) {
    const pushtamp::ui::WidgetRect* w = studio.widgets().Find(name);
    return w ? std::optional<pushtamp::ui::WidgetRect>(*w) : std::nullopt;
  }
  // the drag of AScriptedSessionIsRecordedAndReplays along the grid's middle row, by hand (the
  // script's drag step would wait for the job)
  void Drag(float from, float to) {
    const pushtamp::ui::WidgetRect g = *Widget("teleop.grid");
    const float y = g.y0 + 0.5f * (g.y1 - g.y0);
    auto x = [&](float f) { return g.x0 + f * (g.x1 - g.x0); };
    driver.MoveMouse(x(from), y);
    Frame();
    driver.SetMouseButton(0, true);
    Frame();
    for (int k = 1; k <= 8; ++k) {
      driver.MoveMouse(x(from + (to - from) * k / 8), y);
      Frame();
    }
    driver.SetMouseButton(0, false);
    Frame();
  }
  // a click by hand (a script's click would wait for the job), then the frame the panel acts in
  void ClickByHand(const std::string& name) {
    Frame();
    const pushtamp::ui::WidgetRect w = *Widget(name);
    driver.MoveMouse(w.cx(), w.cy());
    Frame();
    driver.SetMouseButton(0, true);
    Frame();
    driver.SetMouseButton(0, false);
    Frame();
    Frame();
  }
  // stops recording (the bag is closed) and checks that nothing logged an error meanwhile
  void CloseBag() {
    studio.state().record_path.clear();
    Play(R"({"steps": [{"do": "frames", "count": 2}]})");
    EXPECT_EQ(studio.state().log.num_errors(), 0) << studio.state().log.last_error();
  }
  std::string Log() const {
    std::string text;
    for (const auto& line : studio.log().lines()) text += line.text + "\n";
    return text;
  }
};

TEST(TeleopPanel, ADraggedPushRunsAsAJobWhileFramesGoOn) {
  using namespace pushtamp;
  using ui::WidgetRect;
  const fs::path bag = testing_support::TestTempDir() / "pushtamp_teleop_job.bag";
  JobRig r(bag);
  ui::StudioState& s = r.studio.state();
  r.Play(R"({"steps": [{"do": "show_panel", "title": "Teleop"}]})");
  ASSERT_TRUE(r.Widget("teleop.grid") && r.Widget("teleop.grid")->enabled);
  EXPECT_FALSE(r.Widget("teleop.cancel"));
  const scene::Scene before = s.scene;
  const long version = s.scene_version;

  // the push is held on its worker: frames go on, the scene and the robot stay as they were, the
  // panel says what runs and refuses input
  r.Drag(0.15f, 0.5f);
  ASSERT_TRUE(r.gate->WaitHeld()) << "no teleop job started";
  const Eigen::VectorXd q_before = s.robot_q;
  const int frames_before = r.driver.frames();
  for (int k = 0; k < 5; ++k) {
    r.Frame();
    ASSERT_TRUE(r.studio.jobs().busy("teleop"));
    EXPECT_EQ(s.scene_version, version);
    EXPECT_TRUE(SameBlocks(s.scene, before, 0.0));
    EXPECT_TRUE(s.robot_q == q_before);
  }
  EXPECT_EQ(r.driver.frames() - frames_before, 5);
  ASSERT_TRUE(r.Widget("teleop.running"));
  ASSERT_TRUE(r.Widget("teleop.cancel"));
  EXPECT_TRUE(r.Widget("teleop.cancel")->enabled);
  EXPECT_FALSE(r.Widget("teleop.tool.z-")->enabled);
  EXPECT_FALSE(r.Widget("teleop.grid")->enabled);
  // a key jog is refused with a warning saying why; a script's click on a button fails
  bool ctrl = false;
  r.driver.SetKey(ui::keys::KeyFromName("i", &ctrl), true);
  r.Frame();
  r.driver.SetKey(ui::keys::KeyFromName("i", &ctrl), false);
  r.Frame();
  bool refused = false;
  for (const auto& line : s.log.lines()) refused |= line.text.find("refused: push (") != std::string::npos;
  EXPECT_TRUE(refused);
  try {
    r.Play(R"({"steps": [{"do": "click", "widget": "teleop.tool.z-"}]})");
    ADD_FAILURE() << "a click on a jog button went through while the push ran";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'teleop.tool.z-' is disabled"), std::string::npos) << e.what();
  }
  EXPECT_EQ(s.scene_version, version);

  // let it finish: the result lands, the panel is free again
  r.gate->Open();
  r.Play(R"({"steps": [{"do": "wait_idle", "timeout_s": 120}]})");
  EXPECT_NE(s.scene_version, version);
  EXPECT_TRUE(r.Widget("teleop.grid")->enabled);
  EXPECT_FALSE(r.Widget("teleop.cancel"));
  const scene::Scene pushed = s.scene;

  // a second push, cancelled while it runs: undone once it ends, the scene as it was
  r.gate->Close();
  r.Drag(0.5f, 0.15f);
  ASSERT_TRUE(r.gate->WaitHeld());
  r.ClickByHand("teleop.cancel");
  EXPECT_FALSE(r.Widget("teleop.cancel")->enabled);  // asked once
  r.gate->Open();
  r.Play(R"({"steps": [{"do": "wait_idle", "timeout_s": 120}]})");
  EXPECT_TRUE(SameBlocks(s.scene, pushed, 0.0));
  r.CloseBag();

  // the bag: the push, then the cancelled one as a set_state back to the state before it
  const robot::RobotModel model = robot::RobotModel::LoadDefault();
  const record::Recording rec = record::ReadRecording(bag, model);
  ASSERT_EQ(rec.actions.size(), 2u);
  EXPECT_EQ(rec.actions[0]["action"]["type"], "push");
  EXPECT_TRUE(rec.actions[0]["ok"].get<bool>()) << rec.actions[0].dump();
  EXPECT_EQ(rec.actions[1]["action"]["type"], "set_state");
  // the same push run at once (as the panel ran it before, and as replay does) from the recorded
  // start leaves the same cubes as the job did, and it moved one
  record::DefaultActions actions(model);
  teleop::Teleop sync(model, rec.start);
  ASSERT_TRUE(record::Apply(sync, rec.actions[0]["action"], "test", actions.context()).ok);
  EXPECT_FALSE(SameBlocks(sync.Scene(), before, 1e-3));
  EXPECT_TRUE(SameBlocks(pushed, sync.Scene(), 1e-12));
  const record::ReplayReport report = record::Replay(bag, model, actions.context());
  EXPECT_TRUE(report.reproduced) << report.ToJson().dump();
  EXPECT_EQ(report.steps, 2);

  // played back in the panel: each recorded action is a job too; the push held on its worker
  // while frames go on, then every snapshot reproduced
  r.gate->Close();
  // the playback controls are below the fold of the panel: scroll down over its grid first
  const WidgetRect g = *r.Widget("teleop.grid");
  r.driver.MoveMouse(g.cx(), g.cy());
  r.Frame();
  r.driver.Wheel(-20.0f);
  r.Frame();
  r.Frame();
  r.ClickByHand("teleop.play");
  ASSERT_TRUE(r.gate->WaitHeld()) << "no playback job started; log: " << r.Log();
  const long playback_version = s.scene_version;
  for (int k = 0; k < 3; ++k) {
    r.Frame();
    ASSERT_TRUE(r.studio.jobs().busy("teleop"));
    EXPECT_EQ(s.scene_version, playback_version);
  }
  ASSERT_TRUE(r.Widget("teleop.playing"));
  EXPECT_FALSE(r.Widget("teleop.close_playback")->enabled);
  r.gate->Open();
  auto replayed = [&] {
    for (const auto& line : s.log.lines()) {
      if (line.text.rfind("replay: ", 0) == 0) return line.text;
    }
    return std::string();
  };
  // frames until the replay reports, however long its jobs take (120 s only guards against a hang)
  const auto replay_start = std::chrono::steady_clock::now();
  while (replayed().empty() && std::chrono::steady_clock::now() - replay_start < std::chrono::seconds(120)) {
    r.Frame();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(replayed(), "replay: every snapshot reproduced");
  EXPECT_TRUE(SameBlocks(s.scene, pushed, 0.0));
  r.Play(R"({"steps": [{"do": "click", "widget": "teleop.close_playback"}]})");
  EXPECT_EQ(s.log.num_errors(), 0) << s.log.last_error();
  fs::remove(bag);
}

// a scene change made elsewhere while a teleop push runs wins: the push's result does not land,
// the teleop world follows the new scene, and the bag says so with a set_state that replays
TEST(TeleopPanel, ASceneChangedWhileATeleopPushRunsWins) {
  using namespace pushtamp;
  const fs::path bag = testing_support::TestTempDir() / "pushtamp_teleop_job_elsewhere.bag";
  JobRig r(bag);
  ui::StudioState& s = r.studio.state();
  r.Play(R"({"steps": [{"do": "show_panel", "title": "Teleop"}]})");
  r.Drag(0.15f, 0.5f);
  ASSERT_TRUE(r.gate->WaitHeld()) << "no teleop job started";
  ASSERT_TRUE(r.studio.GenerateScene("uniform", 3, 7));
  const scene::Scene generated = s.scene;
  r.gate->Open();
  r.Play(R"({"steps": [{"do": "wait_idle", "timeout_s": 120}, {"do": "frames", "count": 2}]})");
  EXPECT_TRUE(SameBlocks(s.scene, generated, 0.0));
  EXPECT_NE(r.Log().find("finished after the scene changed elsewhere"), std::string::npos) << r.Log();
  r.CloseBag();
  const robot::RobotModel model = robot::RobotModel::LoadDefault();
  const record::Recording rec = record::ReadRecording(bag, model);
  ASSERT_EQ(rec.actions.size(), 2u);
  EXPECT_EQ(rec.actions[0]["action"]["type"], "push");
  EXPECT_EQ(rec.actions[1]["action"]["type"], "set_state");
  EXPECT_TRUE(SameBlocks(rec.snapshots[1].scene, generated, 1e-12));
  record::DefaultActions actions(model);
  const record::ReplayReport report = record::Replay(bag, model, actions.context());
  EXPECT_TRUE(report.reproduced) << report.ToJson().dump();
  fs::remove(bag);
}

}  // namespace
