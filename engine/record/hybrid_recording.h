#pragma once

// a hybrid run recorded as it steps: each push the planner executed (an action with "home": its
// pushes start and end at the scene's start configuration, "by": "hybrid") and the plan's execution
// (execute_plan), each with the scene the planner was left with.
#include "engine/hybrid/hybrid_planner.h"
#include "engine/record/recorder.h"

namespace pushtamp::record {

class HybridRecording {
 public:
  // the recorder's teleop must start at the planner's start scene with the robot at its start
  // configuration: Recorder(path, Teleop(model, scene), ...)
  explicit HybridRecording(Recorder& recorder) : recorder_(recorder) {}
  // after each planner.step(): records what that step executed in bullet
  void AfterStep(const hybrid::HybridPlanner& planner);

 private:
  Recorder& recorder_;
  size_t pushes_ = 0;
  bool executed_ = false;
};

}  // namespace pushtamp::record
