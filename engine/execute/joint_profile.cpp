#include "engine/execute/joint_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/common/error.h"

namespace pushtamp::execute {

namespace {

// the timed part of a configuration
Eigen::VectorXd Pick(const Eigen::VectorXd& q, const std::vector<int>& joints) {
  Eigen::VectorXd out(static_cast<int>(joints.size()));
  for (size_t i = 0; i < joints.size(); ++i) out[static_cast<int>(i)] = q[joints[i]];
  return out;
}

// one straight segment of the path that moves the timed joints
struct Segment {
  int from = 0;          // path index of its start
  double length = 0.0;   // joint-space length of the timed part
  Eigen::VectorXd u;     // unit direction of the timed part
  double v_max = 0.0, a_max = 0.0;  // path speed and acceleration that keep every joint within its limits
};

// a speed profile from v0 to v1 over length s along a segment: up to v_peak, cruise, down
struct Ramp {
  double v0 = 0, v1 = 0, v_peak = 0, a = 0, t_up = 0, t_cruise = 0, t_down = 0;
  Ramp(double length, double v0_in, double v1_in, double v_max, double a_in) : v0(v0_in), v1(v1_in), a(a_in) {
    v_peak = std::min(v_max, std::sqrt(std::max(0.0, a * length + 0.5 * (v0 * v0 + v1 * v1))));
    v_peak = std::max({v_peak, v0, v1});
    t_up = (v_peak - v0) / a;
    t_down = (v_peak - v1) / a;
    const double d = length - (v_peak * v_peak - v0 * v0) / (2 * a) - (v_peak * v_peak - v1 * v1) / (2 * a);
    t_cruise = v_peak > 0.0 ? std::max(0.0, d) / v_peak : 0.0;
  }
  double duration() const { return t_up + t_cruise + t_down; }
  // distance and speed at time t
  void At(double t, double& s, double& sd) const {
    t = std::clamp(t, 0.0, duration());
    if (t < t_up) {
      s = v0 * t + 0.5 * a * t * t;
      sd = v0 + a * t;
      return;
    }
    const double s_up = v0 * t_up + 0.5 * a * t_up * t_up;
    if (t < t_up + t_cruise) {
      s = s_up + v_peak * (t - t_up);
      sd = v_peak;
      return;
    }
    const double r = t - t_up - t_cruise;
    s = s_up + v_peak * t_cruise + v_peak * r - 0.5 * a * r * r;
    sd = v_peak - a * r;
  }
};

// a piece of the timed trajectory: a segment's straight run, or a corner's blend
struct Piece {
  bool blend = false;
  int segment = 0;      // the straight run's segment, or the segment after the corner
  double s_start = 0;   // straight: where along the segment the run starts
  double speed = 0;     // blend: the corner's speed
  double duration = 0;
  Ramp ramp{0, 0, 0, 1, 1};
};

}  // namespace

JointSamples ProfilePath(const std::vector<Eigen::VectorXd>& path, const std::vector<int>& joints,
                         const Eigen::VectorXd& max_velocity, const Eigen::VectorXd& max_acceleration, double dt_s,
                         const CornerBlend& blend) {
  if (!(dt_s > 0.0)) throw Error("execute: the sample time must be > 0");
  if (max_velocity.size() != static_cast<int>(joints.size()) || max_acceleration.size() != static_cast<int>(joints.size()) ||
      !(max_velocity.minCoeff() > 0.0) || !(max_acceleration.minCoeff() > 0.0)) {
    throw Error("execute: one velocity and one acceleration limit > 0 per timed joint");
  }
  if (!(blend.duration_s >= 0.0) || !(blend.deviation_rad >= 0.0)) {
    throw Error("execute: a corner blend's duration and deviation must be >= 0");
  }
  JointSamples out;
  out.dt_s = dt_s;
  if (path.empty()) return out;
  // the segments that move the timed joints, with their directions and limits
  std::vector<Segment> segs;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd d = Pick(path[i + 1], joints) - Pick(path[i], joints);
    const double len = d.norm();
    if (len <= 1e-9) continue;
    Segment s;
    s.from = static_cast<int>(i);
    s.length = len;
    s.u = d / len;
    s.v_max = s.a_max = std::numeric_limits<double>::infinity();
    for (int j = 0; j < d.size(); ++j) {
      const double uj = std::abs(s.u[j]);
      if (uj < 1e-12) continue;
      s.v_max = std::min(s.v_max, max_velocity[j] / uj);
      s.a_max = std::min(s.a_max, max_acceleration[j] / uj);
    }
    segs.push_back(std::move(s));
  }
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(path.front().size());
  if (segs.empty()) {
    out.q.push_back(path.back());
    out.v.push_back(zero);
    return out;
  }
  const int m = static_cast<int>(segs.size());
  const double T = blend.duration_s;
  // the speed at each corner (c[k] between segments k-1 and k; the ends at rest): within both
  // segments' speeds, the blend's acceleration within every joint's limit, its cut of the corner
  // within the deviation, and half of each neighbouring segment at most
  std::vector<double> c(m + 1, 0.0);
  if (T > 0.0) {
    for (int k = 1; k < m; ++k) {
      const Eigen::VectorXd du = segs[k].u - segs[k - 1].u;
      double v = std::min({segs[k - 1].v_max, segs[k].v_max, std::min(segs[k - 1].length, segs[k].length) / T});
      for (int j = 0; j < du.size(); ++j) {
        if (std::abs(du[j]) > 1e-12) v = std::min(v, max_acceleration[j] * T / std::abs(du[j]));
      }
      if (du.norm() > 1e-12) v = std::min(v, 8.0 * blend.deviation_rad / (T * du.norm()));
      c[k] = v;
    }
  }
  // the speeds each segment's ramp can reach between its corners' blends (x^2 + aT x <= r, each
  // blend taking c T / 2 of the segment): forward, then backward
  auto reachable = [&](double from_speed, double a, double length) {
    const double r = from_speed * from_speed + 2.0 * a * (length - 0.5 * from_speed * T);
    return 0.5 * (-a * T + std::sqrt(a * a * T * T + 4.0 * std::max(0.0, r)));
  };
  for (int k = 0; k < m; ++k) c[k + 1] = std::min(c[k + 1], reachable(c[k], segs[k].a_max, segs[k].length));
  for (int k = m - 1; k >= 0; --k) c[k] = std::min(c[k], reachable(c[k + 1], segs[k].a_max, segs[k].length));
  // the pieces in time order
  std::vector<Piece> pieces;
  double total_s = 0.0;
  for (int k = 0; k < m; ++k) {
    if (k > 0 && c[k] > 0.0) {
      Piece b;
      b.blend = true;
      b.segment = k;
      b.speed = c[k];
      b.duration = T;
      pieces.push_back(b);
      total_s += b.duration;
    }
    Piece p;
    p.segment = k;
    p.s_start = 0.5 * c[k] * T;
    const double straight = std::max(0.0, segs[k].length - 0.5 * (c[k] + c[k + 1]) * T);
    p.ramp = Ramp(straight, c[k], c[k + 1], segs[k].v_max, segs[k].a_max);
    p.duration = p.ramp.duration();
    pieces.push_back(p);
    total_s += p.duration;
  }
  // sample every dt, the last sample at the end
  const int steps = std::max(1, static_cast<int>(std::ceil(total_s / dt_s - 1e-9)));
  size_t piece = 0;
  double piece_start_s = 0.0;
  for (int n = 1; n <= steps; ++n) {
    const double t = n == steps ? total_s : n * dt_s;
    while (piece + 1 < pieces.size() && t > piece_start_s + pieces[piece].duration) {
      piece_start_s += pieces[piece].duration;
      ++piece;
    }
    const Piece& p = pieces[piece];
    const double tau = std::clamp(t - piece_start_s, 0.0, p.duration);
    Eigen::VectorXd q, v_t;
    if (p.blend) {
      // from c u_before to c u_after at constant acceleration, centred on the corner
      const Segment& before = segs[p.segment - 1];
      const Segment& after = segs[p.segment];
      const Eigen::VectorXd& corner = path[after.from];
      const Eigen::VectorXd acc = p.speed * (after.u - before.u) / T;
      const Eigen::VectorXd dq = -0.5 * p.speed * T * before.u + p.speed * before.u * tau + 0.5 * acc * tau * tau;
      q = corner;
      for (size_t j = 0; j < joints.size(); ++j) q[joints[j]] += dq[static_cast<int>(j)];
      v_t = p.speed * before.u + acc * tau;
    } else {
      double s = 0, sd = 0;
      p.ramp.At(tau, s, sd);
      const Segment& seg = segs[p.segment];
      const double f = std::clamp((p.s_start + s) / seg.length, 0.0, 1.0);
      q = path[seg.from] + f * (path[seg.from + 1] - path[seg.from]);
      v_t = seg.u * sd;
    }
    if (n == steps) {
      q = path.back();
      v_t.setZero();
    }
    Eigen::VectorXd v = zero;
    for (size_t j = 0; j < joints.size(); ++j) v[joints[j]] = v_t[static_cast<int>(j)];
    out.q.push_back(std::move(q));
    out.v.push_back(std::move(v));
  }
  return out;
}

}  // namespace pushtamp::execute
