#pragma once

// replay of a demo recording: the recorded actions re-run from the recorded start state in a
// fresh world, each resulting state compared with the recorded snapshot. a stepping object
// (initialize / step, as the searches): the studio plays a recording back one action per step.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/common/step_status.h"
#include "engine/record/action.h"
#include "engine/record/recording.h"
#include "engine/teleop/teleop.h"

namespace pushtamp::record {

// bullet runs the same way on the same build: a replay is expected to reproduce the snapshots
// exactly; these tolerances only absorb last-digit differences
struct ReplayOptions {
  double position_tolerance_m = 1e-6;
  double rotation_tolerance_rad = 1e-6;
  double joint_tolerance_rad = 1e-9;
};

struct ReplayReport {
  std::string file;
  int steps = 0;        // actions replayed
  int total_steps = 0;  // actions recorded
  bool reproduced = true;
  int mismatches = 0;
  int first_mismatch = 0;          // seq of the first action whose state differs (0: none)
  std::string first_mismatch_what;
  double max_position_error_m = 0.0, max_rotation_error_rad = 0.0, max_joint_error_rad = 0.0;
  ReplayOptions options;
  nlohmann::json ToJson() const;
};

class Player {
 public:
  Player(Recording recording, const robot::RobotModel& model, ActionContext& context, const ReplayOptions& options = {});
  ~Player();
  // a world from the start state
  StepStatus initialize();
  // replays the next action: IN_PROGRESS while actions are left, then SOLVED when every snapshot
  // was reproduced, FAILED when one was not
  StepStatus step();

  const Recording& recording() const { return recording_; }
  const ReplayReport& report() const { return report_; }
  int next_step() const { return next_; }  // actions replayed so far
  teleop::Teleop& teleop() { return *teleop_; }

 private:
  Recording recording_;
  const robot::RobotModel& model_;
  ActionContext& context_;
  ReplayReport report_;
  std::unique_ptr<teleop::Teleop> teleop_;
  int next_ = 0;
};

// reads the bag and replays it to the end
ReplayReport Replay(const std::filesystem::path& path, const robot::RobotModel& model, ActionContext& context,
                    const ReplayOptions& options = {});

}  // namespace pushtamp::record
