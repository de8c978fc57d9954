#pragma once

// a joint path timed within velocity and acceleration limits and sampled at the simulation's rate.
// the path's corners are passed without stopping: around each corner the velocity turns from one
// segment's direction to the next at constant acceleration over a short blend (corner_blend_s),
// at a speed small enough that the blend stays within the acceleration limits and cuts the corner
// by at most corner_deviation_rad; along each segment a trapezoidal speed profile runs from one
// corner's speed to the next. the path starts and ends at rest
#include <vector>

#include <Eigen/Core>

namespace pushtamp::execute {

struct JointSamples {
  std::vector<Eigen::VectorXd> q, v;  // one per step, the path's last configuration last
  double dt_s = 0.0;
  double duration_s() const { return dt_s * static_cast<double>(q.size()); }
};

struct CornerBlend {
  double duration_s = 0.05;     // the time the velocity takes to turn at a corner
  double deviation_rad = 5e-4;  // the most a blend may cut a corner (joint-space distance)
};

// joints: the indices of the path's entries that are timed (the arm); the others follow the path
// along each segment and get zero velocity. max_velocity / max_acceleration: one per entry of
// joints, > 0. blend.duration_s 0: every corner is passed at rest
JointSamples ProfilePath(const std::vector<Eigen::VectorXd>& path, const std::vector<int>& joints,
                         const Eigen::VectorXd& max_velocity, const Eigen::VectorXd& max_acceleration, double dt_s,
                         const CornerBlend& blend = {});

}  // namespace pushtamp::execute
