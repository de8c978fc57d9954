#include "engine/motion/trajectory.h"

#include <algorithm>

#include "engine/common/error.h"

namespace pushtamp::motion {

Eigen::VectorXd JointTrajectory::At(double t) const {
  if (q.empty()) throw Error("trajectory: empty");
  if (t <= t_s.front()) return q.front();
  if (t >= t_s.back()) return q.back();
  const size_t i = static_cast<size_t>(std::upper_bound(t_s.begin(), t_s.end(), t) - t_s.begin());
  const double span = t_s[i] - t_s[i - 1];
  const double u = span > 0 ? (t - t_s[i - 1]) / span : 1.0;
  return q[i - 1] + u * (q[i] - q[i - 1]);
}

void JointTrajectory::Append(const JointTrajectory& next) {
  if (next.empty()) return;
  if (empty()) {
    *this = next;
    return;
  }
  const double offset = t_s.back() - next.t_s.front();
  for (size_t i = 1; i < next.q.size(); ++i) {
    t_s.push_back(next.t_s[i] + offset);
    q.push_back(next.q[i]);
  }
}

Eigen::VectorXd JointTrajectory::PeakVelocities() const {
  if (q.empty()) return {};
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(q.front().size());
  for (size_t i = 1; i < q.size(); ++i) {
    const double dt = t_s[i] - t_s[i - 1];
    if (dt <= 0) continue;
    peak = peak.cwiseMax((q[i] - q[i - 1]).cwiseAbs() / dt);
  }
  return peak;
}

JointTrajectory TimeParameterize(const std::vector<Eigen::VectorXd>& path, const Eigen::VectorXd& max_velocity,
                                 double velocity_scale, double min_segment_s) {
  JointTrajectory traj;
  if (path.empty()) return traj;
  traj.t_s.push_back(0.0);
  traj.q.push_back(path.front());
  for (size_t i = 1; i < path.size(); ++i) {
    double dt = min_segment_s;
    const Eigen::VectorXd dq = (path[i] - path[i - 1]).cwiseAbs();
    for (int k = 0; k < dq.size(); ++k) {
      if (max_velocity[k] > 0) dt = std::max(dt, dq[k] / (velocity_scale * max_velocity[k]));
    }
    traj.t_s.push_back(traj.t_s.back() + dt);
    traj.q.push_back(path[i]);
  }
  return traj;
}

}  // namespace pushtamp::motion
