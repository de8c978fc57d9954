#pragma once

// a plan run in bullet. physically (engine/execute): the arm's motors follow each path within the
// published limits, the fingers close on the cube with the hand's force and carry it by friction,
// and every step is watched; or kinematically (links placed, the cube attached at a pick).
// success: every cube on the plate and no failure
#include <optional>
#include <string>
#include <vector>

#include "engine/execute/execute_config.h"
#include "engine/execute/failure.h"
#include "engine/execute/trace.h"
#include "engine/motion/motion_config.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene.h"
#include "engine/tamp/solver.h"

namespace pushtamp::tamp {

struct ExecutionResult {
  scene::Scene scene_after;
  int blocks_on_plate = 0;
  int collisions = 0;                 // unplanned contacts (the run stops at the first)
  std::vector<std::string> problems;  // what went wrong, readable: the failure first, then cubes off the plate
  std::vector<execute::FailureEvent> failures;  // at most one: the run stops at the first
  double simulated_s = 0.0;
  int steps = 0;                      // physics steps
  double max_tracking_error_rad = 0.0;
  double max_torque_fraction = 0.0;   // the largest arm torque over its limit
  // the run as bullet had it, when the config asked for one (ExecuteConfig::trace_rate_hz > 0):
  // its frames' action is the index of the plan step; its last frame is scene_after
  std::optional<execute::ExecutionTrace> trace;
  bool all_on_plate() const { return blocks_on_plate == static_cast<int>(scene_after.blocks.size()); }
  // the one success rule: every cube on the plate, no failure and no problem at all
  bool succeeded() const { return all_on_plate() && failures.empty() && problems.empty(); }
  // the first failure, if any
  std::optional<execute::Failure> failure() const {
    if (failures.empty()) return std::nullopt;
    return failures.front().kind;
  }
  // "success", a failure's name (execute::ToString), "not_on_plate" or "not_solved"
  std::string status() const;
};

// by the config's mode: "physical" (engine/execute) or "kinematic" (the links placed sample by
// sample, the cube attached to the hand at a pick: the former default, kept to compare against)
ExecutionResult ExecutePlan(const robot::RobotModel& model, const scene::Scene& scene, const SolveResult& plan,
                            const motion::MotionConfig& motion,
                            const execute::ExecuteConfig& config = execute::DefaultExecuteConfig());

namespace internal {
ExecutionResult ExecuteKinematic(const robot::RobotModel& model, const scene::Scene& scene, const SolveResult& plan,
                                 const motion::MotionConfig& motion, double trace_rate_hz = 0.0);
ExecutionResult ExecutePhysical(const robot::RobotModel& model, const scene::Scene& scene, const SolveResult& plan,
                                const execute::ExecuteConfig& config);
}  // namespace internal

}  // namespace pushtamp::tamp
