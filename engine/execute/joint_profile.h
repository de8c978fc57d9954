#pragma once

// a joint path timed within velocity and acceleration limits and sampled at the simulation's rate:
// the path is cut into runs at its corners (where the direction turns by more than corner_rad);
// along each run a trapezoidal speed profile starts and ends at rest, with the run's speed and
// acceleration the largest that keep every joint within its limits on every segment
#include <vector>

#include <Eigen/Core>

namespace pushtamp::execute {

struct JointSamples {
  std::vector<Eigen::VectorXd> q, v;  // one per step, the path's last configuration last
  double dt_s = 0.0;
  double duration_s() const { return dt_s * static_cast<double>(q.size()); }
};

// joints: the indices of the path's entries that are timed (the arm); the others keep the path's
// values and get zero velocity. max_velocity / max_acceleration: one per entry of joints, > 0
JointSamples ProfilePath(const std::vector<Eigen::VectorXd>& path, const std::vector<int>& joints,
                         const Eigen::VectorXd& max_velocity, const Eigen::VectorXd& max_acceleration, double dt_s,
                         double corner_rad = 0.02);

}  // namespace pushtamp::execute
