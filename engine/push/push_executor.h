#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/execute/execute_config.h"
#include "engine/motion/motion_config.h"
#include "engine/motion/trajectory.h"
#include "engine/perception/observer.h"
#include "engine/push/push_config.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene.h"

namespace pushtamp::motion {
class MotionPlanner;
class RobotCollisionChecker;
}  // namespace pushtamp::motion
namespace pushtamp::robot {
class InverseKinematics;
}  // namespace pushtamp::robot
namespace pushtamp::sim {
struct CollisionFilter;
class World;
}  // namespace pushtamp::sim

namespace pushtamp::push {

// the planned motion of one push: transit, then approach, line and retreat timed; an empty
// failure means it was found
struct PushPlan {
  std::vector<Eigen::VectorXd> transit;
  motion::JointTrajectory trajectory;
  double retreat_check_s = 0.0;  // when the hand has risen retreat_check_rise_m on the way up
  std::string failure;
  bool transit_wall_capped = false;  // the transit's ompl plan was cut by PushConfig::transit_wall_cap_s
};

// everything one push did and why it counts as valid or not (paper eqs. 4-7)
struct PushResult {
  PushAction action;
  Eigen::Vector3d p_start_W = Eigen::Vector3d::Zero(), p_end_W = Eigen::Vector3d::Zero();

  bool valid_i = false;  // a motion plan exists: transit, approach, push line and retreat
  // a transit plan of this push (either hand yaw) was cut by the wall-clock safety cap, not
  // decided by the check budget: valid_i (and the plan) may be the clock's
  bool transit_wall_capped = false;
  bool valid_e = false;  // the object image changed: ||o - o'||_2 > epsilon
  bool valid_c = false;  // the bin image did not change: ||o_bin - o'_bin||_2 <= epsilon
  bool valid() const { return valid_i && valid_e && valid_c; }
  std::string reason_i, reason_e, reason_c;  // why a flag is false (empty when true)

  double objects_l2 = 0.0, bin_l2 = 0.0, epsilon = 0.0;
  cv::Mat objects_before, objects_after, bin_before, bin_after;  // CV_8U 0 / 1
  // the observation of scene_after: pass it as `before` to the next push of an episode
  perception::Observation observation_after;

  std::vector<Eigen::VectorXd> transit;  // joint path from the start configuration to above the push
  motion::JointTrajectory trajectory;    // approach, push line and retreat, as executed in bullet
  double simulated_s = 0.0;
  double retreat_skipped_s = 0.0;  // the retreat's last part, clear of everything, not stepped
  // the physical push stopped: the contact force passed the panda's collision threshold (or the
  // arm could not follow); valid_i is then false with this reason
  bool force_limited = false;
  std::string force_limit_reason;

  scene::Scene scene_after;    // the scene the next push starts from
  Eigen::VectorXd q_after;     // the robot's configuration after the push
  bool scene_reset = false;    // a wall was hit and the scene was put back as it was

  double plan_s = 0.0, simulate_s = 0.0, observe_s = 0.0;  // wall-clock time of each phase
};

// how many pushes of this process had a transit cut by the wall-clock cap
// (PushResult::transit_wall_capped): each is a Valid_i the clock may have decided. the pusher's
// training and evaluation and the fig. 9 evaluation report it; 0 means none was
long long WallCappedTransits();

// executes push actions: plans the motion, runs it in bullet dynamics so blocks and walls move,
// lets the blocks settle, observes before and after, and judges the push.
// the observer needs a current gl context (render::EglContext) for as long as it is used.
class PushExecutor {
 public:
  PushExecutor(const robot::RobotModel& model, perception::Observer& observer, const PushConfig& config,
               const motion::MotionConfig& motion);

  // q_robot: the robot's full configuration before the push; throws pushtamp::Error for an
  // action outside the grid. `before` may pass the observation of `scene` if it is known.
  PushResult Execute(const scene::Scene& scene, const PushAction& action, const Eigen::VectorXd& q_robot,
                     const perception::Observation* before = nullptr);

  const PushConfig& config() const { return config_; }
  // how pushes run (default: assets/config/execute.json)
  void set_execute_config(const execute::ExecuteConfig& config) { execute_ = config; }
  const robot::RobotModel& model() const { return model_; }

 private:
  // transit above the start, straight down, along the line and up, with the hand at `yaw`
  PushPlan PlanPushAtYaw(const Eigen::Vector3d& p_start_W, const Eigen::Vector3d& p_end_W, double yaw,
                         const Eigen::VectorXd& q_start, motion::RobotCollisionChecker& checker,
                         motion::MotionPlanner& planner, const robot::InverseKinematics& ik,
                         const sim::CollisionFilter& pushing) const;

  // at time t_now_s of the trajectory: every remaining pose of it keeps retreat_clearance_m from
  // every block, wall, plate and the floor, and no body moves fast enough to close that before
  // the trajectory ends. leaves the robot at t_now_s.
  bool RestOfRetreatIsClear(sim::World& world, const motion::JointTrajectory& trajectory, double t_now_s) const;
  // the planned push run in bullet: by the panda's motors (execute.json mode physical) or by
  // kinematic links placed step by step (kinematic); fills the simulation part of the result
  void RunPhysically(const scene::Scene& scene, const PushPlan& plan, PushResult& result) const;
  void RunKinematically(sim::World& world, const PushPlan& plan, PushResult& result) const;

  const robot::RobotModel& model_;
  perception::Observer& observer_;
  PushConfig config_;
  motion::MotionConfig motion_;
  execute::ExecuteConfig execute_ = execute::DefaultExecuteConfig();
};

}  // namespace pushtamp::push
