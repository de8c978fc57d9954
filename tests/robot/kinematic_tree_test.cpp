#include "engine/robot/kinematic_tree.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/robot/robot_model.h"

namespace pushtamp::robot {
namespace {

const KinematicTree& Panda() {
  static const KinematicTree tree = KinematicTree::FromUrdfFile(AssetPath("robots/panda/panda.urdf"));
  return tree;
}

Eigen::VectorXd Q(std::initializer_list<double> arm, double finger = 0.0) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(Panda().num_positions());
  int i = 0;
  for (double v : arm) q[i++] = v;
  q[Panda().PositionIndex("panda_finger_joint1")] = finger;
  return q;
}

TEST(KinematicTree, PandaStructure) {
  const KinematicTree& t = Panda();
  EXPECT_EQ(t.num_positions(), 8);  // 7 arm joints + 1 finger (the second finger mimics it)
  const std::vector<int> chain = t.ChainPositions(t.LinkIndex("panda_link0"), t.LinkIndex("panda_hand_tcp"));
  EXPECT_EQ(chain, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_NEAR(t.position_joint(3).lower, -3.0718, 1e-12);
  EXPECT_NEAR(t.position_joint(5).upper, 3.7525, 1e-12);
  EXPECT_NEAR(t.position_joint(6).max_velocity, 2.61, 1e-12);
  EXPECT_FALSE(t.links()[t.LinkIndex("panda_link3")].collisions.empty());
}

// the two sanity poses of ../shared/reference/panda.md
TEST(KinematicTree, FlangeAtZeroConfiguration) {
  const Eigen::Isometry3d X = Panda().LinkPose(Q({0, 0, 0, 0, 0, 0, 0}), Panda().LinkIndex("panda_link8"));
  EXPECT_NEAR((X.translation() - Eigen::Vector3d(0.088, 0.0, 0.926)).norm(), 0.0, 1e-4);
  EXPECT_NEAR(X.linear().col(2).dot(Eigen::Vector3d(0, 0, -1)), 1.0, 1e-9);
}

TEST(KinematicTree, FlangeAtReadyConfiguration) {
  const Eigen::Isometry3d X = Panda().LinkPose(Q({0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4}),
                                               Panda().LinkIndex("panda_link8"));
  EXPECT_NEAR((X.translation() - Eigen::Vector3d(0.3069, 0.0, 0.5903)).norm(), 0.0, 1e-4);
  EXPECT_NEAR(X.linear().col(2).dot(Eigen::Vector3d(0, 0, -1)), 1.0, 1e-9);
}

TEST(KinematicTree, ToolCentreIs1034mmBelowTheFlange) {
  const Eigen::VectorXd q = Q({0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4});
  const auto X = Panda().LinkPoses(q);
  const Eigen::Isometry3d X_F = X[Panda().LinkIndex("panda_link8")], X_T = X[Panda().LinkIndex("panda_hand_tcp")];
  EXPECT_NEAR((X_F.inverse() * X_T).translation().z(), 0.1034, 1e-12);
  // hand rotated -pi/4 about the flange z
  EXPECT_NEAR(std::atan2((X_F.linear().transpose() * X_T.linear())(1, 0), (X_F.linear().transpose() * X_T.linear())(0, 0)),
              -M_PI / 4, 1e-12);
}

TEST(KinematicTree, MimicFingerMovesOpposite) {
  const KinematicTree& t = Panda();
  const auto X = t.LinkPoses(Q({0, 0, 0, -1.5, 0, 1.5, 0}, 0.03));
  const Eigen::Isometry3d X_H = X[t.LinkIndex("panda_hand")];
  const Eigen::Vector3d left = (X_H.inverse() * X[t.LinkIndex("panda_leftfinger")]).translation();
  const Eigen::Vector3d right = (X_H.inverse() * X[t.LinkIndex("panda_rightfinger")]).translation();
  EXPECT_NEAR(left.y(), 0.03, 1e-12);
  EXPECT_NEAR(right.y(), -0.03, 1e-12);
}

TEST(KinematicTree, JacobianMatchesFiniteDifferences) {
  const KinematicTree& t = Panda();
  const int tcp = t.LinkIndex("panda_hand_tcp");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q = t.MidConfiguration();
    for (int i = 0; i < 7; ++i) q[i] += 0.5 * u(rng);
    const Eigen::MatrixXd J = t.Jacobian(q, tcp);
    const Eigen::Isometry3d X0 = t.LinkPose(q, tcp);
    constexpr double h = 1e-7;
    for (int i = 0; i < t.num_positions(); ++i) {
      Eigen::VectorXd qh = q;
      qh[i] += h;
      const Eigen::Isometry3d X1 = t.LinkPose(qh, tcp);
      const Eigen::Vector3d v = (X1.translation() - X0.translation()) / h;
      const Eigen::AngleAxisd dR(X1.linear() * X0.linear().transpose());
      const Eigen::Vector3d w = dR.angle() * dR.axis() / h;
      EXPECT_NEAR((J.col(i).head<3>() - v).norm(), 0.0, 1e-5) << "joint " << i;
      EXPECT_NEAR((J.col(i).tail<3>() - w).norm(), 0.0, 1e-5) << "joint " << i;
    }
  }
}

TEST(KinematicTree, WrongConfigurationSizeIsAnError) {
  EXPECT_THROW(Panda().LinkPoses(Eigen::VectorXd::Zero(3)), Error);
  EXPECT_THROW(Panda().LinkIndex("panda_link99"), Error);
}

std::string UrdfError(const std::string& xml) {
  try {
    KinematicTree::FromUrdfString(xml, "bad.urdf");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(KinematicTree, MalformedUrdfNamesTheSource) {
  EXPECT_NE(UrdfError("<robot name='r'><link name='a'></robot>").find("bad.urdf: malformed urdf"), std::string::npos);
  const std::string no_limit =
      "<robot name='r'><link name='a'/><link name='b'/>"
      "<joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/></joint></robot>";
  EXPECT_NE(UrdfError(no_limit).find("bad.urdf"), std::string::npos);
  EXPECT_NE(UrdfError("").find("bad.urdf"), std::string::npos);
}

TEST(KinematicTree, MissingUrdfFileIsNamed) {
  try {
    KinematicTree::FromUrdfFile("/nonexistent/robot.urdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
  }
}

TEST(KinematicTree, WorksForAnotherSerialUrdf) {
  // a planar two-link arm: tip at (l1 cos q1 + l2 cos(q1+q2), l1 sin q1 + l2 sin(q1+q2))
  const std::string xml =
      "<robot name='planar'><link name='base'/><link name='l1'/><link name='l2'/><link name='tip'/>"
      "<joint name='j1' type='revolute'><parent link='base'/><child link='l1'/><axis xyz='0 0 1'/>"
      "<limit lower='-3' upper='3' velocity='1' effort='1'/></joint>"
      "<joint name='j2' type='revolute'><parent link='l1'/><child link='l2'/><origin xyz='0.5 0 0'/>"
      "<axis xyz='0 0 1'/><limit lower='-3' upper='3' velocity='1' effort='1'/></joint>"
      "<joint name='t' type='fixed'><parent link='l2'/><child link='tip'/><origin xyz='0.3 0 0'/></joint></robot>";
  const KinematicTree t = KinematicTree::FromUrdfString(xml, "planar.urdf");
  Eigen::VectorXd q(2);
  q << 0.4, -0.9;
  const Eigen::Vector3d p = t.LinkPose(q, t.LinkIndex("tip")).translation();
  EXPECT_NEAR(p.x(), 0.5 * std::cos(0.4) + 0.3 * std::cos(-0.5), 1e-12);
  EXPECT_NEAR(p.y(), 0.5 * std::sin(0.4) + 0.3 * std::sin(-0.5), 1e-12);
  EXPECT_TRUE(t.Adjacent(t.LinkIndex("l1"), t.LinkIndex("l2")));
  EXPECT_FALSE(t.Adjacent(t.LinkIndex("base"), t.LinkIndex("l2")));
}


// the urdf's inertials and effort limits are read (the physical execution's multibody uses them);
// the shipped panda has a mass on every link with geometry
TEST(KinematicTree, ReadsInertialsAndEffortLimits) {
  const std::string xml =
      "<robot name='one'><link name='base'/><link name='l1'><inertial><origin xyz='0.1 0 0' rpy='0 0 1.5707963267948966'/>"
      "<mass value='2.5'/><inertia ixx='1' ixy='0' ixz='0' iyy='2' iyz='0' izz='3'/></inertial></link>"
      "<joint name='j1' type='revolute'><parent link='base'/><child link='l1'/><axis xyz='0 0 1'/>"
      "<limit lower='-3' upper='3' velocity='1' effort='42'/></joint></robot>";
  const KinematicTree t = KinematicTree::FromUrdfString(xml, "one.urdf");
  const Link& l1 = t.links()[t.LinkIndex("l1")];
  EXPECT_DOUBLE_EQ(l1.mass_kg, 2.5);
  EXPECT_NEAR(l1.p_LCom.x(), 0.1, 1e-12);
  // the inertia turned a quarter about z into the link's axes: ixx and iyy swap
  EXPECT_NEAR(l1.I_LCom(0, 0), 2.0, 1e-9);
  EXPECT_NEAR(l1.I_LCom(1, 1), 1.0, 1e-9);
  EXPECT_NEAR(l1.I_LCom(2, 2), 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(t.joints()[t.JointIndex("j1")].max_effort, 42.0);
  EXPECT_EQ(t.links()[t.LinkIndex("base")].mass_kg, 0.0);

  const KinematicTree panda = RobotModel::LoadDefault().tree;
  for (const Link& link : panda.links()) {
    if (!link.collisions.empty()) {
      EXPECT_GT(link.mass_kg, 0.0) << link.name;
    }
  }
  EXPECT_DOUBLE_EQ(panda.joints()[panda.JointIndex("panda_joint2")].max_effort, 87.0);
}

}  // namespace
}  // namespace pushtamp::robot
