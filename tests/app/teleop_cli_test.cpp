// pushtamp teleop --record and pushtamp replay, run as a user would
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_run.h"
#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;

using pushtamp::cli_tests::Cli;
using pushtamp::cli_tests::CliRun;

fs::path TeleopTemp(const std::string& name) {
  return pushtamp::testing_support::TestTempDir() / ("pushtamp_teleop_" + name);
}

// a scene with one cube at the bin centre
fs::path OneCubeScene() {
  const fs::path p = TeleopTemp("scene.json");
  const CliRun gen = Cli("scene --generate uniform --blocks 1 --seed 2 --out " + p.string());
  EXPECT_EQ(gen.code, 0) << gen.out;
  nlohmann::json j = nlohmann::json::parse(std::ifstream(p));
  j["blocks"][0]["pose"] = {{"p_m", {0.5, 0.0, 0.025}}, {"q_wxyz", {1, 0, 0, 0}}};
  std::ofstream(p) << j.dump(2);
  return p;
}

// jogs, a move over the cube, down, grasp, lift, release, and a push
fs::path Script() {
  const fs::path p = TeleopTemp("script.jsonl");
  std::ofstream s(p);
  s << "# open, joint jogs\n"
    << R"({"type": "gripper", "finger_m": 0.04})" << "\n"
    << R"({"type": "jog_joint", "joint": 0, "delta_rad": 0.05})" << "\n"
    << R"({"type": "jog_joint", "joint": 0, "delta_rad": -0.05})" << "\n"
    << R"({"type": "move_arm", "q_rad": [-0.05727, 0.41849, 0.04878, -2.37585, -0.05812, 2.79336, 0.82734]})" << "\n"
    << R"({"type": "jog_tool", "dp_m": [0.0, 0.0, -0.02], "dyaw_rad": 0.0})" << "\n"
    << R"({"type": "jog_tool", "dp_m": [0.01, 0.0, 0.0], "dyaw_rad": 0.1})" << "\n"
    << R"({"type": "grasp"})" << "\n"
    << R"({"type": "release"})" << "\n"
    << R"({"type": "jog_tool", "dp_m": [0.0, 0.0, 0.1], "dyaw_rad": 0.0})" << "\n"
    << R"({"type": "push", "cells": [10, 11, 10, 21]})" << "\n";
  return p;
}

TEST(TeleopCli, ARecordedSessionReplaysAndRosbagReadsIt) {
  const fs::path scene = OneCubeScene(), script = Script(), bag = TeleopTemp("session.bag");
  const CliRun t = Cli("teleop " + scene.string() + " --script " + script.string() + " --record " + bag.string() +
                    " --observe --json");
  ASSERT_EQ(t.code, 0) << t.out;
  const nlohmann::json tj = nlohmann::json::parse(t.out.substr(t.out.find('{')));
  EXPECT_EQ(tj["steps"], 10);
  EXPECT_TRUE(tj["refused"].empty()) << tj.dump();
  ASSERT_TRUE(fs::exists(bag));
  const CliRun r = Cli("replay " + bag.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json rj = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(rj["steps"], 10);
  EXPECT_EQ(rj["reproduced"], true);
  EXPECT_EQ(rj["actions"]["push"], 1);
  EXPECT_GE(rj["observations"].get<int>(), 2);
  const auto info = pushtamp::testing_support::RunShell("rosbag info " + bag.string());
  EXPECT_EQ(info.exit_code(), 0) << info.output;
  EXPECT_NE(info.output.find("sensor_msgs/Image"), std::string::npos) << info.output;
  for (const auto& p : {scene, script, bag}) fs::remove(p);
}

TEST(TeleopCli, ARecordedHybridRunReplays) {
  // the default demo scene (interlock, 5 cubes, seed 0): the solver fails, one push, the plan runs
  const fs::path scene = TeleopTemp("interlock.json"), bag = TeleopTemp("hybrid.bag");
  ASSERT_EQ(Cli("scene --generate interlock --blocks 5 --seed 0 --out " + scene.string()).code, 0);
  const CliRun h = Cli("hybrid " + scene.string() + " --record " + bag.string() + " --json");
  ASSERT_EQ(h.code, 0) << h.out;
  const nlohmann::json hj = nlohmann::json::parse(h.out.substr(h.out.find('{')));
  const int pushes = hj["pushes"].get<int>();
  const CliRun r = Cli("replay " + bag.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json rj = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_EQ(rj["reproduced"], true);
  EXPECT_EQ(rj["steps"], pushes + 1);
  EXPECT_EQ(rj["actions"].value("push", 0), pushes);
  EXPECT_EQ(rj["actions"]["execute_plan"], 1);
  for (const auto& p : {scene, bag}) fs::remove(p);
}

TEST(TeleopCli, BadInputNamesTheFile) {
  const fs::path missing = TeleopTemp("missing.bag");
  CliRun r = Cli("replay " + missing.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(missing.string()), std::string::npos) << r.out;
  const fs::path junk = TeleopTemp("junk.bag");
  std::ofstream(junk) << "#ROSBAG V2.0\nnot really";
  r = Cli("replay " + junk.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(junk.string()), std::string::npos) << r.out;
  const fs::path scene = OneCubeScene(), script = TeleopTemp("bad.jsonl");
  std::ofstream(script) << R"({"type": "jog_joint", "joint": 0, "delta_rad": 0.1})" << "\n{\"type\": \n";
  r = Cli("teleop " + scene.string() + " --script " + script.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(script.string() + ":2"), std::string::npos) << r.out;
  // a malformed action is found before any runs: recorded too, the error names the line, no bag
  const fs::path later = TeleopTemp("bad_later.jsonl"), bag = TeleopTemp("bad_later.bag");
  std::ofstream(later) << R"({"type": "jog_joint", "joint": 0, "delta_rad": 0.1})" << "\n"
                       << R"({"type": "jog_joint", "joint": 9, "delta_rad": 0.1})" << "\n";
  r = Cli("teleop " + scene.string() + " --script " + later.string() + " --record " + bag.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(later.string() + ":2: field 'joint'"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(bag));
  for (const auto& p : {junk, scene, script, later}) fs::remove(p);
}

}  // namespace
