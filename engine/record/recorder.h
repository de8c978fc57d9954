#pragma once

// a demo recording: a session's actions (teleoperation, applied proposals, hybrid runs) with the
// states they left, as a ros 1 bag. topics (docs/record.md):
//   /pushtamp/info         std_msgs/String          json: format, version, robot, joint names, teleop options
//   /pushtamp/actions      std_msgs/String          json per action: {"seq", "action", "ok", "reason", "steps", "t_s"}
//   /pushtamp/scene        std_msgs/String          json per state: {"seq", "snapshot"} (seq 0: the start)
//   /joint_states          sensor_msgs/JointState   the robot's positions after each action
//   /pushtamp/observation  sensor_msgs/Image mono8  the binary object image (0 / 255), when the cubes moved
//   /pushtamp/observation_bin  sensor_msgs/Image mono8  the binary bin image
// stamps: the wall clock when recording began plus the simulated time since.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/record/action.h"
#include "engine/record/bag.h"
#include "engine/record/recording.h"
#include "engine/teleop/teleop.h"

namespace pushtamp::perception {
struct Observation;
}  // namespace pushtamp::perception

namespace pushtamp::record {

struct RecorderOptions {
  BagCompression compression = BagCompression::kLz4;
  // an observation is recorded at the start and after an action that moved a cube or a wall
  // further than this (needs an observer)
  double observe_change_m = 0.001;
  // the wall-clock start of the stamps; 0: now
  double start_stamp_s = 0.0;
};

// renders a scene's binary observation (e.g. perception::Observer::Observe with its gl context current)
using ObserveFn = std::function<perception::Observation(const scene::Scene&)>;

class Recorder {
 public:
  // rebases the teleop (so the recording depends only on its start state) and writes the info
  // message and the start state. without observe no observations are recorded.
  Recorder(const std::filesystem::path& path, teleop::Teleop& teleop, ActionContext& context,
           ObserveFn observe = nullptr, const RecorderOptions& options = {});
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // applies an action to the teleop and records it with the state it left (record::Apply with
  // source() as the source, then RecordApplied)
  teleop::MoveResult Apply(const nlohmann::json& action);
  // records an action the caller has applied to the teleop itself (the studio's teleop panel
  // applies a push on a worker and records it only when it was not cancelled meanwhile)
  void RecordApplied(const nlohmann::json& action, const teleop::MoveResult& result);
  // the source the next action's errors name: "action N"
  std::string source() const { return "action " + std::to_string(seq_ + 1); }
  // records an action done elsewhere (a hybrid run's push or execution) that left `after`; the
  // teleop is reset to `after`. replay re-runs the action from the state before.
  void RecordOutcome(const nlohmann::json& action, const teleop::MoveResult& result, const teleop::Snapshot& after);
  // closes the bag (FILE.active -> FILE)
  void Close();

  int steps() const { return seq_; }
  const std::filesystem::path& path() const { return writer_.path(); }
  teleop::Teleop& teleop() { return teleop_; }

 private:
  void Record(const nlohmann::json& action, const teleop::MoveResult& result);
  void WriteState();
  double Stamp();

  BagWriter writer_;
  teleop::Teleop& teleop_;
  ActionContext& context_;
  ObserveFn observe_;
  RecorderOptions options_;
  double t0_s_ = 0.0, last_stamp_s_ = 0.0;
  int seq_ = 0;
  scene::Scene last_observed_;
  bool observed_ = false;
};

}  // namespace pushtamp::record
