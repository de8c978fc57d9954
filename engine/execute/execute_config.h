#pragma once

// the physical execution's settings: the panda's published limits and hand (assets/config/robot.json)
// and how the motors follow a plan and what counts as a failure (assets/config/execute.json);
// docs/execute.md gives each number's source
#include <filesystem>
#include <string>

#include <Eigen/Core>

namespace pushtamp::execute {

// "physical": the panda in physics (PhysicalArm); "kinematic": the links placed sample by sample
// and the cube attached to the hand at a pick (tamp::ExecutePlan's former behaviour)
enum class ExecutionMode { kKinematic, kPhysical };
const char* ToString(ExecutionMode mode);
ExecutionMode ExecutionModeByName(const std::string& name);  // throws naming the choices

struct ExecuteConfig {
  ExecutionMode mode = ExecutionMode::kPhysical;       // how plans run (tamp::ExecutePlan)
  ExecutionMode push_mode = ExecutionMode::kKinematic; // how pushes run (push::PushExecutor)
  // robot.json "limits", per arm joint
  Eigen::VectorXd max_velocity_radps, max_acceleration_radps2, max_torque_nm;
  // robot.json "hand"
  double grasp_force_n = 70.0;
  double finger_speed_mps = 0.05;
  double max_opening_m = 0.04;  // per finger
  double collision_force_threshold_n = 20.0;
  // execute.json
  double velocity_scale = 0.5, acceleration_scale = 0.5;  // of the limits, for the planned motions
  double approach_velocity_scale = 0.5;  // of the velocity limits, near the cubes (approach, lift, lower, retreat)
  // corners of a path are passed without stopping (joint_profile.h)
  double corner_blend_s = 0.05, corner_deviation_rad = 5e-4;
  double position_gain = 0.3, velocity_gain = 1.0;        // bullet's joint motor
  double tracking_tolerance_rad = 0.05;
  double pad_friction = 1.0;
  int solver_iterations = 20;  // bullet's constraint solver, per step of the execution's world
  double grasp_gap_tolerance_m = 0.002;  // closed this far past the cube's width: missed
  double grasp_close_timeout_s = 1.5;
  double slip_tolerance_m = 0.005, slip_tolerance_rad = 0.05;
  double drop_distance_m = 0.02;  // the cube this far from where the hand held it: dropped
  double neighbour_tolerance_m = 0.002, neighbour_tolerance_rad = 0.02;
  double settle_s = 1.0;  // physics after the last step before the cubes are counted
  // tamp::ExecutePlan: the scene a plan runs on is at rest (settled, or read back after one), so
  // its cubes and walls start asleep in bullet and wake when touched (sim::WorldOptions::start_asleep):
  // awake, resting cubes creep in bullet (docs/execute.md). false for a scene that may not be at rest
  bool scene_starts_at_rest = true;
  // set in code, not in execute.json: > 0 records the run's ExecutionTrace at this simulated rate
  // (engine/execute/trace.h; the studio asks for it). off (0) by default: evaluate and the
  // benchmarks record nothing
  double trace_rate_hz = 0.0;
};

// errors name the file and the field
ExecuteConfig LoadExecuteConfig(const std::filesystem::path& robot_json, const std::filesystem::path& execute_json);
// assets/config/robot.json and assets/config/execute.json
const ExecuteConfig& DefaultExecuteConfig();

}  // namespace pushtamp::execute
