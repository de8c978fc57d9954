#pragma once

// an action's json (engine/record/action.h) read and checked without a world: what the teleop
// scripts and the recordings hold, before Apply runs it. the checks that need the world's state
// (a held cube, the executor's grid, the robot's joint count of a plan or snapshot) stay in Apply.
// tests/fuzz/fuzz_teleop.cpp and fuzz_recording.cpp compile this file alone.
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/push/push_config.h"
#include "engine/tamp/solver.h"
#include "engine/teleop/snapshot.h"

namespace pushtamp::record {

struct ParsedAction {
  std::string type;
  int joint = 0;                                  // jog_joint
  double delta_rad = 0.0;                         // jog_joint
  Eigen::Vector3d dp_W = Eigen::Vector3d::Zero(); // jog_tool
  double dyaw_rad = 0.0;                          // jog_tool
  Eigen::VectorXd q_arm;                          // move_arm
  double finger_m = 0.0;                          // gripper
  int steps = 0;                                  // wait
  push::PushAction cells;                         // push
  bool home = false;                              // push
  tamp::SolveResult plan;                         // execute_plan
  teleop::Snapshot snapshot;                      // set_state
};

// a malformed action throws pushtamp::Error naming source and the field; arm_joints is the
// robot's arm joint count (the range of jog_joint's joint, the length of move_arm's q_rad)
ParsedAction ParseAction(const nlohmann::json& action, const std::string& source, int arm_joints);

// the plan an execute_plan action carries (only what tamp::ExecutePlan reads); errors name source
tamp::SolveResult PlanFromJson(const nlohmann::json& plan, const std::string& source);

}  // namespace pushtamp::record
