#pragma once

#include <vector>

#include <Eigen/Core>

namespace pushtamp::motion {

// a joint-space path with times: piecewise linear between waypoints
struct JointTrajectory {
  std::vector<double> t_s;
  std::vector<Eigen::VectorXd> q;

  bool empty() const { return q.empty(); }
  double duration_s() const { return t_s.empty() ? 0.0 : t_s.back() - t_s.front(); }
  // the configuration at time t (clamped to the ends)
  Eigen::VectorXd At(double t) const;
  // appends another trajectory after this one (its first waypoint replaces our last)
  void Append(const JointTrajectory& next);
  // largest |dq/dt| of each joint over all segments
  Eigen::VectorXd PeakVelocities() const;
};

// times for waypoints: each segment lasts long enough that no joint exceeds
// velocity_scale * max_velocity, and at least min_segment_s
JointTrajectory TimeParameterize(const std::vector<Eigen::VectorXd>& path, const Eigen::VectorXd& max_velocity,
                                 double velocity_scale, double min_segment_s = 0.0);

}  // namespace pushtamp::motion
