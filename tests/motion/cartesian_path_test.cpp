#include "engine/motion/cartesian_path.h"

#include <gtest/gtest.h>

#include "tests/motion/motion_fixture.h"

namespace pushtamp::motion {
namespace {

TEST(CartesianPath, ToolFollowsTheLineWithBoundedJointSteps) {
  MotionFixture f;
  const Eigen::VectorXd q0 = f.Reach({0.42, -0.14, 0.15}, 0.3);
  ASSERT_GT(q0.size(), 0);
  const Eigen::Isometry3d goal = TopDownPose({0.58, -0.14, 0.15}, 0.3);
  const CartesianPath p = PlanCartesianLine(f.model, f.ik, q0, goal, 0.005, 0.12, &f.checker);
  ASSERT_TRUE(p.success) << p.failure;
  EXPECT_GE(p.q.size(), 32u);  // 16 cm at 5 mm
  const Eigen::Vector3d a = f.model.ToolPose(q0).translation(), b = goal.translation();
  for (size_t i = 0; i < p.q.size(); ++i) {
    const Eigen::Isometry3d X = f.model.ToolPose(p.q[i]);
    const Eigen::Vector3d p_W = X.translation();
    const double off_line = ((p_W - a).cross(b - a)).norm() / (b - a).norm();
    EXPECT_LT(off_line, 1e-3) << "sample " << i;
    EXPECT_LT(AngleBetween(X.linear(), goal.linear()), 0.01);
    if (i > 0) {
      EXPECT_LE((p.q[i] - p.q[i - 1]).cwiseAbs().maxCoeff(), 0.12);
    }
  }
  EXPECT_LT((f.model.ToolPose(p.q.back()).translation() - b).norm(), 1e-3);
}

TEST(CartesianPath, LineIntoABlockStopsWithTheCollision) {
  MotionFixture f;
  const Eigen::Vector3d block = f.scene.blocks[0].p_WB;
  const Eigen::VectorXd above = f.Reach(block + Eigen::Vector3d(0, 0, 0.12));
  ASSERT_GT(above.size(), 0);
  const CartesianPath p = PlanCartesianLine(f.model, f.ik, above, TopDownPose(block, 0.0), 0.005, 0.12, &f.checker);
  EXPECT_FALSE(p.success);
  EXPECT_NE(p.failure.find("collision"), std::string::npos) << p.failure;
  EXPECT_GT(p.reached_fraction, 0.3);
  EXPECT_LT(p.reached_fraction, 1.0);
  EXPECT_GT(p.failed_q.size(), 0);
}

TEST(CartesianPath, OutOfReachFails) {
  MotionFixture f;
  const CartesianPath p =
      PlanCartesianLine(f.model, f.ik, f.q_start, TopDownPose({1.4, 0.0, 0.1}, 0.0), 0.005, 0.12, nullptr);
  EXPECT_FALSE(p.success);
  EXPECT_FALSE(p.failure.empty());
}

}  // namespace
}  // namespace pushtamp::motion
