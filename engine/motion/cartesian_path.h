#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/motion/robot_collision_checker.h"
#include "engine/robot/inverse_kinematics.h"

namespace pushtamp::motion {

struct CartesianPath {
  bool success = false;
  std::vector<Eigen::VectorXd> q;  // full configurations, one per sample, the start included
  double reached_fraction = 0.0;   // of the line, before a failure
  std::string failure;             // why it stopped, empty on success
  Eigen::VectorXd failed_q;        // the sample that failed a collision check, if one did
};

// the tool along a straight line (position linear, rotation slerp) from its pose at q_start to
// X_WT_goal: ik at every step_m, each seeded with the previous solution, never jumping a joint by
// more than max_joint_jump_rad. with a checker, every sample must pass it under the filter.
CartesianPath PlanCartesianLine(const robot::RobotModel& model, const robot::InverseKinematics& ik,
                                const Eigen::VectorXd& q_start, const Eigen::Isometry3d& X_WT_goal, double step_m,
                                double max_joint_jump_rad, RobotCollisionChecker* checker = nullptr,
                                const sim::CollisionFilter* filter = nullptr);

}  // namespace pushtamp::motion
