#include "engine/record/recorder.h"

#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "engine/perception/observer.h"
#include "engine/render/egl_context.h"
#include "tests/record/record_support.h"
#include "tests/support/test_support.h"

namespace pushtamp::record {
namespace {

using testing::Cubes;
using testing::Model;

std::vector<BagMessage> OnTopic(const std::vector<BagMessage>& all, const std::string& topic) {
  std::vector<BagMessage> out;
  for (const BagMessage& m : all) {
    if (m.topic == topic) out.push_back(m);
  }
  return out;
}

TEST(Recorder, WritesInfoStatesActionsAndJointStates) {
  const auto path = testing_support::TestTempDir() / "pushtamp_recorder.bag";
  ActionContext context;
  teleop::Teleop t(Model(), Cubes({{0.5, 0.0}}));
  const std::vector<nlohmann::json> session = testing::PickSession(t.q());
  {
    Recorder r(path, t, context, nullptr, {BagCompression::kLz4, 0.001, 1000.0});
    for (const nlohmann::json& a : session) r.Apply(a);
    EXPECT_EQ(r.steps(), static_cast<int>(session.size()));
    r.Close();
  }
  const std::vector<BagMessage> all = ReadBag(path);
  const auto info = OnTopic(all, kInfoTopic);
  ASSERT_EQ(info.size(), 1u);
  const nlohmann::json j = nlohmann::json::parse(info[0].text);
  EXPECT_EQ(j["format"], "pushtamp-demo");
  EXPECT_EQ(j["joint_names"].size(), static_cast<size_t>(Model().tree.num_positions()));
  const auto actions = OnTopic(all, kActionTopic);
  const auto states = OnTopic(all, kSceneTopic);
  const auto joints = OnTopic(all, kJointTopic);
  ASSERT_EQ(actions.size(), session.size());
  ASSERT_EQ(states.size(), session.size() + 1);
  ASSERT_EQ(joints.size(), session.size() + 1);
  EXPECT_TRUE(OnTopic(all, kObservationTopic).empty());  // no observer
  // stamps start at the given wall clock and follow the simulated time
  EXPECT_NEAR(states[0].stamp_s, 1000.0, 1e-3);
  // in recording order; a state's snapshot and joint state share a stamp
  for (size_t k = 1; k < all.size(); ++k) EXPECT_GE(all[k].stamp_s, all[k - 1].stamp_s);
  for (size_t k = 1; k < states.size(); ++k) EXPECT_GT(states[k].stamp_s, states[k - 1].stamp_s);
  const nlohmann::json last = nlohmann::json::parse(actions.back().text);
  EXPECT_EQ(last["seq"], static_cast<int>(session.size()));
  EXPECT_NEAR(states.back().stamp_s - states[0].stamp_s, last["t_s"].get<double>(), 1e-3);
  // each action is recorded as applied, the grasp succeeded
  for (size_t k = 0; k < session.size(); ++k) {
    const nlohmann::json a = nlohmann::json::parse(actions[k].text);
    EXPECT_EQ(a["action"], session[k]);
    EXPECT_TRUE(a["ok"].get<bool>()) << a.dump();
  }
  // the joint states are the snapshots' configurations
  const nlohmann::json s_end = nlohmann::json::parse(states.back().text)["snapshot"];
  for (int i = 0; i < Model().tree.num_positions(); ++i) {
    EXPECT_EQ(joints.back().joint_names[i], Model().tree.position_joint(i).name);
    EXPECT_EQ(joints.back().joint_positions[i], s_end["q_rad"][i].get<double>());
  }
  // rosbag's own reader (python3-rosbag, installed by scripts/setup) reads the file
  const testing_support::ShellRun info_run = testing_support::RunShell("rosbag info " + path.string());
  ASSERT_EQ(info_run.exit_code(), 0) << info_run.output;
  for (const char* topic : {kInfoTopic, kActionTopic, kSceneTopic, kJointTopic}) {
    EXPECT_NE(info_run.output.find(topic), std::string::npos) << info_run.output;
  }
  EXPECT_NE(info_run.output.find("sensor_msgs/JointState"), std::string::npos) << info_run.output;
  EXPECT_NE(info_run.output.find("lz4"), std::string::npos) << info_run.output;
  std::filesystem::remove(path);
}

TEST(Recorder, RecordsObservationsWhenTheCubesMove) {
  auto context_gl = render::EglContext::Create();
  perception::Observer observer(perception::DefaultObservationConfig());
  const auto path = testing_support::TestTempDir() / "pushtamp_recorder_obs.bag";
  ActionContext context;
  teleop::Teleop t(Model(), Cubes({{0.5, 0.0}}));
  const std::vector<nlohmann::json> session = testing::PickSession(t.q());
  {
    Recorder r(path, t, context, [&](const scene::Scene& s) { return observer.Observe(s); });
    for (const nlohmann::json& a : session) r.Apply(a);
    r.Close();
  }
  const std::vector<BagMessage> all = ReadBag(path);
  const auto obs = OnTopic(all, kObservationTopic);
  const auto bin = OnTopic(all, kBinObservationTopic);
  // the start, and the actions that carried the cube (not the ones before the grasp)
  ASSERT_GE(obs.size(), 2u);
  EXPECT_LT(obs.size(), session.size() + 1);
  EXPECT_EQ(bin.size(), obs.size());
  EXPECT_EQ(obs[0].encoding, "mono8");
  EXPECT_EQ(obs[0].rows, observer.config().rows);
  EXPECT_EQ(obs[0].cols, observer.config().cols);
  // the first image shows the cube (some 255 pixels), only 0 and 255 appear
  int on = 0;
  for (std::uint8_t p : obs[0].pixels) {
    EXPECT_TRUE(p == 0 || p == 255);
    on += p == 255;
  }
  EXPECT_GT(on, 10);
  std::filesystem::remove(path);
}

// rosbag's python reader (debian's python3-rosbag, installed by scripts/setup: what rqt_bag reads
// bags with) reads every message of a recording with observations: the same topics, types and
// counts as ours, images of the observer's size in mono8, joint states with every joint
TEST(Recorder, RosbagsPythonReaderReadsEveryMessage) {
  auto context_gl = render::EglContext::Create();
  perception::Observer observer(perception::DefaultObservationConfig());
  const auto path = testing_support::TestTempDir() / "pushtamp_recorder_python.bag";
  ActionContext context;
  teleop::Teleop t(Model(), Cubes({{0.5, 0.0}}));
  {
    Recorder r(path, t, context, [&](const scene::Scene& s) { return observer.Observe(s); });
    for (const nlohmann::json& a : testing::PickSession(t.q())) r.Apply(a);
    r.Close();
  }
  const std::vector<BagMessage> all = ReadBag(path);
  // /usr/bin/python3 first: debian's python, where python3-rosbag lives
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const testing_support::ShellRun run = testing_support::RunShell(
      python + " " + std::string(PUSHTAMP_TEST_DATA_DIR) + "/read_bag.py " + path.string());
  ASSERT_EQ(run.exit_code(), 0) << "python3-rosbag could not read the bag (scripts/setup installs it):\n" << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output.substr(run.output.find('{')));
  EXPECT_EQ(j["messages"], static_cast<int>(all.size()));
  EXPECT_EQ(j["compression"], "lz4");
  std::map<std::string, int> counts;
  std::map<std::string, std::string> types;
  for (const BagMessage& m : all) {
    ++counts[m.topic];
    types[m.topic] = m.type;
  }
  ASSERT_EQ(j["topics"].size(), counts.size()) << j.dump(1);
  for (const auto& [topic, n] : counts) {
    ASSERT_TRUE(j["topics"].contains(topic)) << topic << " " << j.dump(1);
    const nlohmann::json& e = j["topics"][topic];
    EXPECT_EQ(e["count"], n) << topic;
    EXPECT_EQ(e["read"], n) << topic;
    EXPECT_EQ(e["type"], types[topic]) << topic;
  }
  for (const char* topic : {kInfoTopic, kActionTopic, kSceneTopic, kJointTopic, kObservationTopic, kBinObservationTopic}) {
    EXPECT_TRUE(j["topics"].contains(topic)) << topic << " " << j.dump(1);
  }
  EXPECT_EQ(j["topics"][kActionTopic]["type"], "std_msgs/String");
  const nlohmann::json& joints = j["topics"][kJointTopic];
  EXPECT_EQ(joints["type"], "sensor_msgs/JointState");
  EXPECT_EQ(joints["names"], Model().tree.num_positions());
  EXPECT_EQ(joints["positions"], Model().tree.num_positions());
  const std::vector<BagMessage> ours = OnTopic(all, kJointTopic);
  for (int i = 0; i < Model().tree.num_positions(); ++i) {
    EXPECT_EQ(joints["last_position"][i].get<double>(), ours.back().joint_positions[i]) << i;
  }
  for (const char* topic : {kObservationTopic, kBinObservationTopic}) {
    const nlohmann::json& image = j["topics"][topic];
    EXPECT_EQ(image["type"], "sensor_msgs/Image") << topic;
    EXPECT_EQ(image["encoding"], "mono8") << topic;
    EXPECT_EQ(image["width"], observer.config().cols) << topic;
    EXPECT_EQ(image["height"], observer.config().rows) << topic;
    EXPECT_EQ(image["step"], observer.config().cols) << topic;
    EXPECT_EQ(image["bytes"], observer.config().rows * observer.config().cols) << topic;
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pushtamp::record
