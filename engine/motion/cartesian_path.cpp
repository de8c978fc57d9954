#include "engine/motion/cartesian_path.h"

#include <cmath>
#include <cstdio>

#include "engine/common/rotation.h"

namespace pushtamp::motion {

CartesianPath PlanCartesianLine(const robot::RobotModel& model, const robot::InverseKinematics& ik,
                                const Eigen::VectorXd& q_start, const Eigen::Isometry3d& X_WT_goal, double step_m,
                                double max_joint_jump_rad, RobotCollisionChecker* checker,
                                const sim::CollisionFilter* filter) {
  CartesianPath path;
  const Eigen::Isometry3d X_start = model.ToolPose(q_start);
  const double length = (X_WT_goal.translation() - X_start.translation()).norm();
  const double angle = AngleBetween(X_start.linear(), X_WT_goal.linear());
  // enough samples for both the distance and the turn (a step of rotation ~ 0.05 rad)
  const int steps = std::max(1, static_cast<int>(std::ceil(std::max(length / step_m, angle / 0.05))));
  const Eigen::Quaterniond r0(X_start.linear()), r1(X_WT_goal.linear());
  auto fail = [&](int i, const std::string& why) {
    path.reached_fraction = static_cast<double>(i - 1) / steps;
    path.failure = why;
    return path;
  };
  auto check = [&](const Eigen::VectorXd& q) {
    if (!checker) return true;
    return filter ? checker->Valid(q, *filter) : checker->Valid(q);
  };
  if (!check(q_start)) return fail(1, "the start configuration is in collision");
  path.q.push_back(q_start);
  robot::IkOptions options;
  options.max_attempts = 1;  // stay on the branch of the previous sample
  options.max_iterations = 60;
  for (int i = 1; i <= steps; ++i) {
    const double u = static_cast<double>(i) / steps;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = X_start.translation() + u * (X_WT_goal.translation() - X_start.translation());
    X.linear() = r0.slerp(u, r1).toRotationMatrix();
    const robot::IkResult r = ik.Solve(X, path.q.back(), options);
    char where[64];
    std::snprintf(where, sizeof(where), " at %.0f%% of the line", 100.0 * u);
    if (!r.success) return fail(i, std::string("no ik solution") + where);
    const double jump = (r.q - path.q.back()).cwiseAbs().maxCoeff();
    if (jump > max_joint_jump_rad) {
      char why[96];
      std::snprintf(why, sizeof(why), "a joint jumps %.3f rad", jump);
      return fail(i, why + std::string(where));
    }
    if (!check(r.q)) {
      path.failed_q = r.q;
      return fail(i, std::string("collision") + where);
    }
    path.q.push_back(r.q);
  }
  path.success = true;
  path.reached_fraction = 1.0;
  return path;
}

}  // namespace pushtamp::motion
