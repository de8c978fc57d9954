#include "engine/record/replay.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/perception/observer.h"
#include "engine/push/push_executor.h"
#include "engine/record/recorder.h"
#include "engine/render/egl_context.h"
#include "tests/record/record_support.h"
#include "tests/support/test_support.h"

namespace pushtamp::record {
namespace {

using testing::ErrorOf;

using testing::Cubes;
using testing::Model;

std::filesystem::path ReplayTemp(const std::string& name) { return testing_support::TestTempDir() / name; }

// the pick session recorded to path, from a state a few jogs into the session
void RecordPickSession(const std::filesystem::path& path) {
  ActionContext context;
  teleop::Teleop t(Model(), Cubes({{0.5, 0.0}, {0.45, 0.1}}));
  ASSERT_TRUE(t.JogJoint(2, 0.05).ok);  // before the recording: replay starts from its start state
  Recorder r(path, t, context);
  for (const nlohmann::json& a : testing::PickSession(t.q())) r.Apply(a);
  r.Close();
}

// copies a bag message by message, letting edit change or drop (return false) each
void CopyBag(const std::filesystem::path& from, const std::filesystem::path& to,
             const std::function<bool(BagMessage&)>& edit) {
  BagWriter w(to);
  for (BagMessage m : ReadBag(from)) {
    if (!edit(m)) continue;
    if (m.type == "std_msgs/String") w.WriteText(m.topic, m.stamp_s, m.text);
    if (m.type == "sensor_msgs/JointState") w.WriteJointState(m.topic, m.stamp_s, m.joint_names, m.joint_positions);
    if (m.type == "sensor_msgs/Image") w.WriteMono8(m.topic, m.stamp_s, m.rows, m.cols, m.pixels.data(), "");
  }
  w.Close();
}


TEST(Replay, ATeleoperationDemoReplaysWithEverySnapshotReproduced) {
  const auto path = ReplayTemp("pushtamp_replay_pick.bag");
  RecordPickSession(path);
  ActionContext context;
  const ReplayReport r = Replay(path, Model(), context);
  EXPECT_TRUE(r.reproduced) << r.ToJson().dump();
  EXPECT_EQ(r.steps, static_cast<int>(testing::PickSession(Model().FullPositions(Eigen::VectorXd::Zero(7), 0.0)).size()));
  EXPECT_EQ(r.steps, r.total_steps);
  EXPECT_EQ(r.mismatches, 0);
  EXPECT_EQ(r.max_position_error_m, 0.0);
  EXPECT_EQ(r.ToJson()["reproduced"], true);
  // the replayed world ends where the recording does: the cube carried, turned and set down
  const Recording rec = ReadRecording(path, Model());
  Player p(rec, Model(), context);
  StepStatus s = p.initialize();
  while (s == StepStatus::IN_PROGRESS) s = p.step();
  EXPECT_EQ(s, StepStatus::SOLVED);
  const Eigen::Isometry3d X_end = p.teleop().world().BodyPose("block_0");
  EXPECT_GT((X_end.translation().head<2>() - Eigen::Vector2d(0.5, 0.0)).norm(), 0.04);
  EXPECT_NEAR(X_end.translation().z(), 0.025, 2e-3);
  EXPECT_GT(Eigen::AngleAxisd(X_end.linear()).angle(), 0.3);
  EXPECT_TRUE(teleop::Compare(p.teleop().State(), rec.snapshots.back()).Within(0, 0, 0));
  std::filesystem::remove(path);
}

TEST(Replay, ARecordingThatStartsWithACubeInTheHandReplays) {
  // grasped and lifted before the recording: its start state holds the cube, and the replay's
  // world is rebuilt from it with the fingers squeezing the cube (no attachment)
  const auto path = ReplayTemp("pushtamp_replay_held.bag");
  ActionContext context;
  teleop::Teleop t(Model(), Cubes({{0.5, 0.0}}));
  for (const nlohmann::json& a : testing::PickSession(t.q())) {
    Apply(t, a, "session", context);
    if (a["type"] == "grasp") break;
  }
  ASSERT_TRUE(t.held());
  ASSERT_TRUE(t.JogTool(Eigen::Vector3d(0, 0, 0.03), 0.0).ok);
  {
    Recorder r(path, t, context);
    ASSERT_TRUE(t.held());
    EXPECT_TRUE(r.Apply(JogToolAction(Eigen::Vector3d(0, 0.04, 0.01), 0.1)).ok);
    EXPECT_TRUE(r.Apply(ReleaseAction()).ok);
    r.Close();
  }
  const Recording rec = ReadRecording(path, Model());
  ASSERT_TRUE(rec.start.held);
  EXPECT_NEAR(rec.snapshots[0].scene.blocks[0].p_WB.y(), 0.04, 3e-3);  // carried in the hand
  const ReplayReport report = Replay(path, Model(), context);
  EXPECT_TRUE(report.reproduced) << report.ToJson().dump();
  EXPECT_EQ(report.max_position_error_m, 0.0);
  EXPECT_EQ(report.max_joint_error_rad, 0.0);
  std::filesystem::remove(path);
}

TEST(Replay, AChangedSnapshotIsReportedAsNotReproduced) {
  const auto path = ReplayTemp("pushtamp_replay_src.bag");
  const auto tampered = ReplayTemp("pushtamp_replay_tampered.bag");
  RecordPickSession(path);
  // move block_1 by 1 cm in the state after action 5
  CopyBag(path, tampered, [](BagMessage& m) {
    if (m.topic != kSceneTopic) return true;
    nlohmann::json j = nlohmann::json::parse(m.text);
    if (j["seq"] == 5) {
      j["snapshot"]["scene"]["blocks"][1]["pose"]["p_m"][0] = j["snapshot"]["scene"]["blocks"][1]["pose"]["p_m"][0].get<double>() + 0.01;
      m.text = j.dump();
    }
    return true;
  });
  ActionContext context;
  const ReplayReport r = Replay(tampered, Model(), context);
  EXPECT_FALSE(r.reproduced);
  EXPECT_EQ(r.mismatches, 1);
  EXPECT_EQ(r.first_mismatch, 5);
  EXPECT_NE(r.first_mismatch_what.find("block_1"), std::string::npos) << r.first_mismatch_what;
  EXPECT_NEAR(r.max_position_error_m, 0.01, 1e-9);
  EXPECT_EQ(r.steps, r.total_steps);
  std::filesystem::remove(path);
  std::filesystem::remove(tampered);
}

TEST(Replay, BadRecordingsNameTheFile) {
  const auto path = ReplayTemp("pushtamp_replay_bad_src.bag");
  RecordPickSession(path);
  ActionContext context;
  auto expect = [&](const std::filesystem::path& file, const std::string& what) {
    const std::string e = ErrorOf([&] { Replay(file, Model(), context); });
    EXPECT_NE(e.find(file.string()), std::string::npos) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  expect(ReplayTemp("pushtamp_missing.bag"), "no such bag file");
  // a bag that is not a recording
  const auto other = ReplayTemp("pushtamp_replay_other.bag");
  {
    BagWriter w(other);
    w.WriteText("/chatter", 1.0, "hello");
  }
  expect(other, "not a pushtamp recording");
  // an action dropped: the recording is incomplete
  const auto dropped = ReplayTemp("pushtamp_replay_dropped.bag");
  CopyBag(path, dropped, [](BagMessage& m) {
    return !(m.topic == kActionTopic && nlohmann::json::parse(m.text)["seq"] == 4);
  });
  expect(dropped, "action 4 is missing");
  // a snapshot that is not json
  const auto garbled = ReplayTemp("pushtamp_replay_garbled.bag");
  CopyBag(path, garbled, [](BagMessage& m) {
    if (m.topic == kSceneTopic && m.text.find("\"seq\":2") != std::string::npos) m.text = "{\"seq\": 2, \"snapsh";
    return true;
  });
  expect(garbled, "/pushtamp/scene message 2: not json");
  // a bad field in an action, named with its message
  const auto field = ReplayTemp("pushtamp_replay_field.bag");
  CopyBag(path, field, [](BagMessage& m) {
    if (m.topic != kActionTopic) return true;
    nlohmann::json j = nlohmann::json::parse(m.text);
    if (j["seq"] == 3) j["action"]["dp_m"] = "up";
    m.text = j.dump();
    return true;
  });
  expect(field, "action 3: field 'dp_m'");
  // a recording of the kinematic teleop (version 1): told to record again
  const auto old = ReplayTemp("pushtamp_replay_version1.bag");
  CopyBag(path, old, [](BagMessage& m) {
    if (m.topic != kInfoTopic) return true;
    nlohmann::json j = nlohmann::json::parse(m.text);
    j["version"] = 1;
    m.text = j.dump();
    return true;
  });
  expect(old, "version 1 was recorded with the kinematic teleop");
  // a truncated file
  const auto cut = ReplayTemp("pushtamp_replay_cut.bag");
  {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  }
  expect(cut, "not a readable ros bag");
  for (const auto& p : {path, other, dropped, garbled, field, old, cut}) std::filesystem::remove(p);
}

TEST(Replay, AManualPushReplaysInBullet) {
  auto gl = render::EglContext::Create();
  perception::Observer observer(perception::DefaultObservationConfig());
  push::PushExecutor executor(Model(), observer, push::DefaultPushConfig(), motion::DefaultMotionConfig());
  ActionContext context;
  context.pusher = [&]() -> push::PushExecutor& { return executor; };
  const auto path = ReplayTemp("pushtamp_replay_push.bag");
  // a cube at the bin centre pushed 6 cm along +y from the cell beside it
  teleop::Teleop t(Model(), Cubes({{0.5, 0.0}}));
  const scene::Scene before = t.Scene();
  {
    Recorder r(path, t, context, [&](const scene::Scene& s) { return observer.Observe(s); });
    const teleop::MoveResult m = r.Apply(PushAction({10, 11, 10, 21}));
    ASSERT_TRUE(m.ok) << m.reason;
    r.Apply(JogJointAction(0, 0.1));
    r.Close();
  }
  EXPECT_GT(t.Scene().blocks[0].p_WB.y() - before.blocks[0].p_WB.y(), 0.02);
  const ReplayReport r = Replay(path, Model(), context);
  EXPECT_TRUE(r.reproduced) << r.ToJson().dump();
  EXPECT_EQ(r.steps, 2);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pushtamp::record
