#pragma once

// the recording format (docs/record.md): the topics of a demo bag, the teleop options as json and
// the reader. no world here: tests/fuzz/fuzz_recording.cpp compiles this file with bag.cpp alone.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/robot/robot_model.h"
#include "engine/teleop/snapshot.h"
#include "engine/teleop/teleop.h"

namespace pushtamp::record {

// 2: the teleop is the physical panda (issue 26); a version 1 bag was recorded with kinematic links
// and an attached cube and does not replay in physics
inline constexpr int kFormatVersion = 2;
inline constexpr const char* kInfoTopic = "/pushtamp/info";
inline constexpr const char* kActionTopic = "/pushtamp/actions";
inline constexpr const char* kSceneTopic = "/pushtamp/scene";
inline constexpr const char* kJointTopic = "/joint_states";
inline constexpr const char* kObservationTopic = "/pushtamp/observation";
inline constexpr const char* kBinObservationTopic = "/pushtamp/observation_bin";

nlohmann::json ToJson(const teleop::TeleopOptions& options);
// errors name source and the field
teleop::TeleopOptions TeleopOptionsFromJson(const nlohmann::json& json, const std::string& source);

// a recording read and checked: the info, the start state, the actions and the states they left
struct Recording {
  std::string file;
  nlohmann::json info;
  teleop::TeleopOptions options;
  teleop::Snapshot start;
  std::vector<nlohmann::json> actions;       // actions[k] is seq k + 1 as recorded ({"action", "ok", ...})
  std::vector<teleop::Snapshot> snapshots;   // snapshots[k]: the state after actions[k]
  int joint_states = 0, observations = 0;    // messages on those topics
};
// throws pushtamp::Error naming the file (and the message and field) for a missing or unreadable
// bag, one that is not a pushtamp recording, or a malformed message
Recording ReadRecording(const std::filesystem::path& path, const robot::RobotModel& model);

}  // namespace pushtamp::record
