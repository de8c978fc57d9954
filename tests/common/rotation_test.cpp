#include "engine/common/rotation.h"

#include <cmath>

#include <gtest/gtest.h>

namespace pushtamp {
namespace {

TEST(Rotation, RpyRoundTrip) {
  const Eigen::Vector3d rpy(0.3, -0.7, 2.1);
  EXPECT_TRUE(RpyFromRotation(RotationFromRpy(rpy)).isApprox(rpy, 1e-12));
}

TEST(Rotation, TopDownPosePointsDownWithYaw) {
  const Eigen::Isometry3d X = TopDownPose({0.5, 0.1, 0.2}, 0.4);
  EXPECT_TRUE(X.linear().col(2).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_NEAR(YawOf(X.linear()), 0.4, 1e-12);
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(0.5, 0.1, 0.2)));
}

TEST(Rotation, AngleBetween) {
  const Eigen::Matrix3d a = RotationFromRpy({0, 0, 0.25});
  const Eigen::Matrix3d b = RotationFromRpy({0, 0, -0.5});
  EXPECT_NEAR(AngleBetween(a, b), 0.75, 1e-12);
}

}  // namespace
}  // namespace pushtamp
