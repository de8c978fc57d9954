#include "engine/execute/joint_profile.h"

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

// finite differences of the samples stay within the limits; the path's last configuration is the
// last sample; the untimed entry (a finger) keeps the path's value
TEST(JointProfile, StaysWithinTheLimitsAndEndsOnTheLastWaypoint) {
  const std::vector<Eigen::VectorXd> path = {Q(0, 0), Q(0.4, 0.1), Q(0.8, 0.2), Q(0.8, -0.5)};
  Eigen::VectorXd v_max(2), a_max(2);
  v_max << 1.0, 0.5;
  a_max << 4.0, 2.0;
  const double dt = 1.0 / 240.0;
  const JointSamples s = ProfilePath(path, {0, 1}, v_max, a_max, dt);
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
  // the corner at the third waypoint (joint 2 turns back) is passed at rest
  bool stopped_at_corner = false;
  for (size_t k = 0; k < s.q.size(); ++k) {
    if ((s.q[k] - path[2]).norm() < 1e-9) stopped_at_corner = s.v[k].norm() < 1e-9;
  }
  EXPECT_TRUE(stopped_at_corner);
  // the duration is at least what the slowest joint needs at its speed limit
  EXPECT_GE(s.duration_s(), 0.7 / 0.5);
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
}

}  // namespace
}  // namespace pushtamp::execute
