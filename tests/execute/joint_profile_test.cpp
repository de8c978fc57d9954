#include "engine/execute/joint_profile.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/error.h"

namespace pushtamp::execute {
namespace {

Eigen::VectorXd Q(double a, double b, double finger = 0.03) {
  Eigen::VectorXd q(3);
  q << a, b, finger;
  return q;
}

// finite differences of the samples within the limits, the path's last configuration last, the
// untimed entry (a finger) as the path has it
void ExpectWithinLimits(const std::vector<Eigen::VectorXd>& path, const JointSamples& s, const Eigen::VectorXd& v_max,
                        const Eigen::VectorXd& a_max, double dt) {
  ASSERT_GT(s.q.size(), 10u);
  EXPECT_LT((s.q.back() - path.back()).norm(), 1e-9);
  Eigen::VectorXd q_prev = path.front(), v_prev = Eigen::VectorXd::Zero(3);
  for (size_t k = 0; k < s.q.size(); ++k) {
    const Eigen::VectorXd v = (s.q[k] - q_prev) / dt;
    for (int j = 0; j < 2; ++j) {
      EXPECT_LE(std::abs(v[j]), v_max[j] * 1.02 + 1e-9) << "step " << k << " joint " << j;
      EXPECT_LE(std::abs(s.v[k][j]), v_max[j] + 1e-9) << "step " << k << " joint " << j;
      EXPECT_LE(std::abs(v[j] - v_prev[j]) / dt, a_max[j] * 1.05 + 1e-6) << "step " << k << " joint " << j;
    }
    EXPECT_EQ(s.q[k][2], 0.03);
    q_prev = s.q[k];
    v_prev = v;
  }
}

// the distance from q to the polyline
double DistanceToPath(const std::vector<Eigen::VectorXd>& path, const Eigen::VectorXd& q) {
  double best = 1e9;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i].head<2>(), b = path[i + 1].head<2>();
    const double f = std::clamp((q.head<2>() - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (q.head<2>() - (a + f * (b - a))).norm());
  }
  return best;
}

TEST(JointProfile, StaysWithinTheLimitsAndEndsOnTheLastWaypoint) {
  const std::vector<Eigen::VectorXd> path = {Q(0, 0), Q(0.4, 0.1), Q(0.8, 0.2), Q(0.8, -0.5)};
  Eigen::VectorXd v_max(2), a_max(2);
  v_max << 1.0, 0.5;
  a_max << 4.0, 2.0;
  const double dt = 1.0 / 240.0;
  for (const double blend_s : {0.0, 0.05}) {
    SCOPED_TRACE(blend_s);
    const JointSamples s = ProfilePath(path, {0, 1}, v_max, a_max, dt, CornerBlend{blend_s, 5e-4});
    ExpectWithinLimits(path, s, v_max, a_max, dt);
    // the duration is at least what the slowest joint needs at its speed limit
    EXPECT_GE(s.duration_s(), 0.7 / 0.5);
    // every sample within the blend's deviation of the path
    for (const Eigen::VectorXd& q : s.q) EXPECT_LE(DistanceToPath(path, q), 5e-4 + 1e-9);
  }
  // without blends the sharp corner at the third waypoint (joint 2 turns back) is passed at rest
  const JointSamples at_rest = ProfilePath(path, {0, 1}, v_max, a_max, dt, CornerBlend{0.0, 0.0});
  bool stopped_at_corner = false;
  for (size_t k = 0; k < at_rest.q.size(); ++k) {
    if ((at_rest.q[k] - path[2]).norm() < 1e-9) stopped_at_corner = at_rest.v[k].norm() < 1e-9;
  }
  EXPECT_TRUE(stopped_at_corner);
}

// a gently curving path (an approach solved by ik, each sample turning 0.05 rad) is passed without
// stopping: the speed never falls to zero between the ends, and it takes less than 0.6 of the time
// of stopping at every corner
TEST(JointProfile, GentleCornersArePassedWithoutStopping) {
  std::vector<Eigen::VectorXd> path;
  for (int i = 0; i <= 6; ++i) path.push_back(Q(0.08 * std::cos(0.05 * i) * i, 0.08 * std::sin(0.05 * i) * i));
  Eigen::VectorXd v_max(2), a_max(2);
  v_max << 1.0, 1.0;
  a_max << 7.5, 7.5;
  const double dt = 1.0 / 240.0;
  const JointSamples blended = ProfilePath(path, {0, 1}, v_max, a_max, dt, CornerBlend{0.05, 5e-4});
  const JointSamples stopping = ProfilePath(path, {0, 1}, v_max, a_max, dt, CornerBlend{0.0, 0.0});
  ExpectWithinLimits(path, blended, v_max, a_max, dt);
  ExpectWithinLimits(path, stopping, v_max, a_max, dt);
  for (size_t k = 5; k + 5 < blended.v.size(); ++k) EXPECT_GT(blended.v[k].norm(), 0.05) << "step " << k;
  EXPECT_LT(blended.duration_s(), 0.6 * stopping.duration_s());
  for (const Eigen::VectorXd& q : blended.q) EXPECT_LE(DistanceToPath(path, q), 5e-4 + 1e-9);
}

TEST(JointProfile, APathThatDoesNotMoveIsOneSampleAndBadLimitsAreRefused) {
  Eigen::VectorXd v(2), a(2);
  v << 1, 1;
  a << 1, 1;
  const JointSamples still = ProfilePath({Q(0.1, 0.2), Q(0.1, 0.2)}, {0, 1}, v, a, 0.01);
  ASSERT_EQ(still.q.size(), 1u);
  EXPECT_EQ(still.v[0].norm(), 0.0);
  Eigen::VectorXd zero(2);
  zero << 1, 0;
  EXPECT_THROW(ProfilePath({Q(0, 0), Q(1, 1)}, {0, 1}, v, zero, 0.01), Error);
  EXPECT_THROW(ProfilePath({Q(0, 0), Q(1, 1)}, {0, 1}, v, a, 0.0), Error);
  EXPECT_THROW(ProfilePath({Q(0, 0), Q(1, 1)}, {0}, v, a, 0.01), Error);
  EXPECT_THROW(ProfilePath({Q(0, 0), Q(1, 1)}, {0, 1}, v, a, 0.01, CornerBlend{-0.1, 5e-4}), Error);
}

}  // namespace
}  // namespace pushtamp::execute
