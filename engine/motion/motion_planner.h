#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/motion/motion_config.h"
#include "engine/motion/robot_collision_checker.h"

namespace pushtamp::motion {

struct PlanResult {
  bool solved = false;
  std::vector<Eigen::VectorXd> path;  // full configurations, start and goal included
  std::string status;                 // "direct", "planned" or why it failed
  double planning_time_s = 0.0;
  long long collision_checks = 0;
  bool hit_time_limit = false;        // ompl was stopped by the time cap, not by its budget or a path
};

// joint-space motion planning for the arm with ompl. the arm's positions are planned, the
// others (fingers) held at the start's values. a straight joint-space segment that is valid is
// returned as it is; otherwise the configured ompl planner runs with a seeded sampler until it
// finds a path, spends MotionConfig::max_validity_checks, or reaches the time cap; with a budget,
// the same inputs and seed give the same path at any load. paths are simplified (shortcuts, seeded).
class MotionPlanner {
 public:
  MotionPlanner(RobotCollisionChecker& checker, const MotionConfig& config);
  ~MotionPlanner();

  PlanResult Plan(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to);
  // the same under a collision filter other than the checker's full one
  PlanResult Plan(const Eigen::VectorXd& q_from, const Eigen::VectorXd& q_to, const sim::CollisionFilter& filter);

  const MotionConfig& config() const { return config_; }
  // the time cap of the next plans (MotionConfig::time_limit_s)
  void set_time_limit_s(double s) { config_.time_limit_s = s; }

 private:
  RobotCollisionChecker& checker_;
  MotionConfig config_;
};

}  // namespace pushtamp::motion
