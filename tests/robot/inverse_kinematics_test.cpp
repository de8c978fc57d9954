#include "engine/robot/inverse_kinematics.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/common/rotation.h"
#include "engine/robot/robot_model.h"

namespace pushtamp::robot {
namespace {

const RobotModel& PandaModel() {
  static const RobotModel m = RobotModel::LoadDefault();
  return m;
}

Eigen::VectorXd StartSeed() {
  const Eigen::VectorXd q_arm = (Eigen::VectorXd(7) << 0, 0, 0, -0.5, 0, 0.5, 0).finished();
  return PandaModel().FullPositions(q_arm, 0.0);
}

// 1000 random top-down tool poses over the bin interior; the gripper is symmetric under a half
// turn, so yaws in [-pi/2, pi/2] cover every distinct top grasp
TEST(InverseKinematics, TopDownPosesOverTheBin) {
  const RobotModel& m = PandaModel();
  const InverseKinematics ik(m.tree, m.base_link, m.tool_link);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> ux(0.39, 0.61), uy(-0.17, 0.17), uz(0.02, 0.20), uyaw(-M_PI / 2, M_PI / 2);
  const Eigen::VectorXd lo = m.tree.LowerLimits(), hi = m.tree.UpperLimits();
  constexpr int kPoses = 1000;
  int solved = 0;
  for (int i = 0; i < kPoses; ++i) {
    const Eigen::Isometry3d target = TopDownPose({ux(rng), uy(rng), uz(rng)}, uyaw(rng));
    IkOptions options;
    options.seed = static_cast<std::uint64_t>(i);
    const IkResult r = ik.Solve(target, StartSeed(), options);
    if (!r.success) continue;
    // check independently with forward kinematics
    const Eigen::Isometry3d X = m.ToolPose(r.q);
    const double dp = (X.translation() - target.translation()).norm();
    const double dr = AngleBetween(X.linear(), target.linear());
    ASSERT_LE(dp, 1e-3) << "pose " << i;
    ASSERT_LE(dr, 0.01) << "pose " << i;
    ASSERT_LE(std::abs(r.position_error_m - dp), 1e-9);
    for (int k : m.arm) {
      ASSERT_GE(r.q[k], lo[k]) << "pose " << i << " joint " << k;
      ASSERT_LE(r.q[k], hi[k]) << "pose " << i << " joint " << k;
    }
    ++solved;
  }
  RecordProperty("solved", solved);
  EXPECT_GE(solved, 990) << solved << " of " << kPoses;
}

TEST(InverseKinematics, UnreachablePoseFails) {
  const RobotModel& m = PandaModel();
  const InverseKinematics ik(m.tree, m.base_link, m.tool_link);
  IkOptions options;
  options.max_attempts = 5;
  const IkResult r = ik.Solve(TopDownPose({1.5, 0.0, 0.1}, 0.0), StartSeed(), options);
  EXPECT_FALSE(r.success);
  EXPECT_GT(r.position_error_m, 0.3);
  EXPECT_EQ(r.attempts, 5);
}

TEST(InverseKinematics, SameSeedSameAnswer) {
  const RobotModel& m = PandaModel();
  const InverseKinematics ik(m.tree, m.base_link, m.tool_link);
  IkOptions options;
  options.seed = 9;
  const Eigen::Isometry3d target = TopDownPose({0.45, 0.12, 0.05}, 1.2);
  EXPECT_EQ(ik.Solve(target, StartSeed(), options).q, ik.Solve(target, StartSeed(), options).q);
}

}  // namespace
}  // namespace pushtamp::robot
