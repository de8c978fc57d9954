#include "engine/motion/trajectory.h"

#include <gtest/gtest.h>

namespace pushtamp::motion {
namespace {

TEST(Trajectory, TimesRespectScaledVelocityLimitsAndInterpolate) {
  const Eigen::Vector2d v_max(1.0, 2.0);
  const std::vector<Eigen::VectorXd> path = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 3)};
  const JointTrajectory t = TimeParameterize(path, v_max, 0.5);
  ASSERT_EQ(t.t_s.size(), 3u);
  EXPECT_DOUBLE_EQ(t.t_s[1], 2.0);        // 1 rad at 0.5 rad/s
  EXPECT_DOUBLE_EQ(t.t_s[2], 2.0 + 3.0);  // 3 rad at 1 rad/s
  EXPECT_TRUE((t.PeakVelocities().array() <= 0.5 * v_max.array() + 1e-12).all());
  EXPECT_TRUE(t.At(1.0).isApprox(Eigen::Vector2d(0.5, 0)));
  EXPECT_TRUE(t.At(-1.0).isApprox(path.front()));
  EXPECT_TRUE(t.At(99.0).isApprox(path.back()));
}

TEST(Trajectory, MinimumSegmentTimeAndAppend) {
  const Eigen::VectorXd v_max = Eigen::VectorXd::Constant(1, 10.0);
  JointTrajectory a = TimeParameterize({Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 0.01)}, v_max,
                                       1.0, 0.05);
  EXPECT_DOUBLE_EQ(a.duration_s(), 0.05);
  const JointTrajectory b = TimeParameterize({Eigen::VectorXd::Constant(1, 0.01), Eigen::VectorXd::Constant(1, 1.01)},
                                             v_max, 1.0);
  a.Append(b);
  EXPECT_EQ(a.q.size(), 3u);
  EXPECT_DOUBLE_EQ(a.duration_s(), 0.05 + 0.1);
}

}  // namespace
}  // namespace pushtamp::motion
