#include "engine/execute/joint_profile.h"

#include <algorithm>
#include <cmath>

#include "engine/common/error.h"

namespace pushtamp::execute {

namespace {

// the arm part of a configuration
Eigen::VectorXd Pick(const Eigen::VectorXd& q, const std::vector<int>& joints) {
  Eigen::VectorXd out(static_cast<int>(joints.size()));
  for (size_t i = 0; i < joints.size(); ++i) out[static_cast<int>(i)] = q[joints[i]];
  return out;
}

// a trapezoidal (or triangular) profile over length L: position and speed at time t
struct Trapezoid {
  double length = 0, v_max = 0, a_max = 0, t_ramp = 0, t_total = 0, v_peak = 0;
  Trapezoid(double L, double v, double a) : length(L), v_max(v), a_max(a) {
    if (L * a < v * v) {  // never reaches v: a triangle
      v_peak = std::sqrt(L * a);
      t_ramp = v_peak / a;
      t_total = 2.0 * t_ramp;
    } else {
      v_peak = v;
      t_ramp = v / a;
      t_total = 2.0 * t_ramp + (L - v * v / a) / v;
    }
  }
  void At(double t, double& s, double& sd) const {
    t = std::clamp(t, 0.0, t_total);
    if (t < t_ramp) {
      s = 0.5 * a_max * t * t;
      sd = a_max * t;
    } else if (t > t_total - t_ramp) {
      const double r = t_total - t;
      s = length - 0.5 * a_max * r * r;
      sd = a_max * r;
    } else {
      s = 0.5 * a_max * t_ramp * t_ramp + v_peak * (t - t_ramp);
      sd = v_peak;
    }
  }
};

}  // namespace

JointSamples ProfilePath(const std::vector<Eigen::VectorXd>& path, const std::vector<int>& joints,
                         const Eigen::VectorXd& max_velocity, const Eigen::VectorXd& max_acceleration, double dt_s,
                         double corner_rad) {
  if (!(dt_s > 0.0)) throw Error("execute: the sample time must be > 0");
  if (max_velocity.size() != static_cast<int>(joints.size()) || max_acceleration.size() != static_cast<int>(joints.size()) ||
      !(max_velocity.minCoeff() > 0.0) || !(max_acceleration.minCoeff() > 0.0)) {
    throw Error("execute: one velocity and one acceleration limit > 0 per timed joint");
  }
  JointSamples out;
  out.dt_s = dt_s;
  if (path.empty()) return out;
  // the segments that move the arm, with their directions
  std::vector<int> seg_from;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    if ((Pick(path[i + 1], joints) - Pick(path[i], joints)).norm() > 1e-9) seg_from.push_back(static_cast<int>(i));
  }
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(path.front().size());
  if (seg_from.empty()) {
    out.q.push_back(path.back());
    out.v.push_back(zero);
    return out;
  }
  // runs of segments whose direction turns by at most corner_rad
  std::vector<std::vector<int>> runs{{seg_from[0]}};
  for (size_t k = 1; k < seg_from.size(); ++k) {
    const Eigen::VectorXd a = (Pick(path[seg_from[k - 1] + 1], joints) - Pick(path[seg_from[k - 1]], joints)).normalized();
    const Eigen::VectorXd b = (Pick(path[seg_from[k] + 1], joints) - Pick(path[seg_from[k]], joints)).normalized();
    const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
    if (angle > corner_rad) runs.emplace_back();
    runs.back().push_back(seg_from[k]);
  }
  for (const std::vector<int>& run : runs) {
    // arc length in joint space; the run's speed and acceleration along it
    std::vector<double> s_at{0.0};
    double v_s = 1e9, a_s = 1e9;
    for (int i : run) {
      const Eigen::VectorXd d = Pick(path[i + 1], joints) - Pick(path[i], joints);
      const double len = d.norm();
      s_at.push_back(s_at.back() + len);
      for (int j = 0; j < d.size(); ++j) {
        const double u = std::abs(d[j]) / len;
        if (u < 1e-12) continue;
        v_s = std::min(v_s, max_velocity[j] / u);
        a_s = std::min(a_s, max_acceleration[j] / u);
      }
    }
    const Trapezoid profile(s_at.back(), v_s, a_s);
    const int steps = std::max(1, static_cast<int>(std::ceil(profile.t_total / dt_s)));
    size_t seg = 0;
    for (int k = 1; k <= steps; ++k) {
      double s = 0, sd = 0;
      profile.At(k == steps ? profile.t_total : k * dt_s, s, sd);
      while (seg + 1 < run.size() && s > s_at[seg + 1]) ++seg;
      const int i = run[seg];
      const double len = s_at[seg + 1] - s_at[seg];
      const double f = std::clamp((s - s_at[seg]) / len, 0.0, 1.0);
      Eigen::VectorXd q = path[i] + f * (path[i + 1] - path[i]);
      Eigen::VectorXd v = zero;
      const Eigen::VectorXd d = path[i + 1] - path[i];
      for (int j : joints) v[j] = d[j] / len * sd;
      out.q.push_back(std::move(q));
      out.v.push_back(std::move(v));
    }
  }
  return out;
}

}  // namespace pushtamp::execute
