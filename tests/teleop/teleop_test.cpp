#include "engine/teleop/teleop.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::teleop {
namespace {

const robot::RobotModel& Model() {
  static const robot::RobotModel model = robot::RobotModel::LoadDefault();
  return model;
}

// the empty bin with one cube at p_xy, yaw 0
scene::Scene OneCube(const Eigen::Vector2d& p_xy) {
  const scene::GeneratorConfig config = scene::DefaultGeneratorConfig();
  scene::Scene s = scene::EmptyScene(config);
  scene::Box b;
  b.name = "block_0";
  b.size_m = Eigen::Vector3d::Constant(config.block_edge_m);
  b.mass_kg = config.block_mass_kg;
  b.friction = config.block_friction;
  b.p_WB = Eigen::Vector3d(p_xy.x(), p_xy.y(), config.block_edge_m / 2.0);
  s.blocks.push_back(b);
  scene::Validate(s, "test scene");
  return s;
}

// a top-down tool pose over (x, y) at height z, hand yaw 0
Eigen::Isometry3d TopDown(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// the arm to a top-down pose (ik with restarts, then one joint-space move)
void GoTopDown(Teleop& t, double x, double y, double z) {
  robot::InverseKinematics ik(Model().tree, Model().base_link, Model().tool_link);
  robot::IkOptions o;
  o.seed = 1;
  const robot::IkResult r = ik.Solve(TopDown(x, y, z), t.q(), o);
  ASSERT_TRUE(r.success);
  ASSERT_TRUE(t.MoveArmTo(Model().ArmPositions(r.q)).ok);
}

// how closely the measured joints follow the command at rest, and the tool its commanded pose
// (measured on these moves: tracking errors below 1e-4 rad, the tool within 0.1 mm)
constexpr double kTrack_rad = 1e-3;
constexpr double kTool_m = 5e-4;

// the bullet pose of link `name` against the kinematic tree's fk at the teleop's configuration
void ExpectBulletFollowsFk(Teleop& t, const std::string& name) {
  const Eigen::Isometry3d X_fk = Model().tree.LinkPose(t.q(), Model().tree.LinkIndex(name));
  const Eigen::Isometry3d X_sim = t.world().BodyPose(name);
  EXPECT_LT((X_fk.translation() - X_sim.translation()).norm(), 1e-6) << name;
  EXPECT_LT(Eigen::AngleAxisd(X_fk.linear().transpose() * X_sim.linear()).angle(), 1e-5) << name;
}

TEST(Teleop, JointJogMovesTheToolAsFkSays) {
  Teleop t(Model(), OneCube({0.5, 0.1}));
  const Eigen::VectorXd q0 = t.q_arm();
  const MoveResult r = t.JogJoint(0, 0.1);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_GT(r.steps, 0);
  // the motors were commanded there exactly, and the joints followed within the tracking they
  // showed (measured: under 1e-4 rad at rest)
  const Eigen::VectorXd q_cmd = Model().ArmPositions(t.q_commanded());
  EXPECT_NEAR(q_cmd[0], q0[0] + 0.1, 1e-12);
  for (int i = 1; i < 7; ++i) EXPECT_EQ(q_cmd[i], q0[i]);
  EXPECT_NEAR(t.q_arm()[0], q0[0] + 0.1, kTrack_rad);
  for (int i = 1; i < 7; ++i) EXPECT_NEAR(t.q_arm()[i], q0[i], kTrack_rad) << i;
  EXPECT_LT(t.arm().max_tracking_error_rad(), t.arm().config().tracking_tolerance_rad);
  // the tool turned about the base axis by 0.1 rad, as fk of the new configuration says
  Eigen::VectorXd q1 = t.q();
  const Eigen::Isometry3d X_expected = Model().ToolPose(q1);
  EXPECT_TRUE(t.ToolPose().isApprox(X_expected));
  const Eigen::Vector3d p0 = Model().ToolPose(Model().FullPositions(q0, t.finger_m())).translation();
  const double turned = std::atan2(t.ToolPose().translation().y(), t.ToolPose().translation().x()) -
                        std::atan2(p0.y(), p0.x());
  EXPECT_NEAR(turned, 0.1, kTrack_rad);
  // the robot is a bullet multibody driven by its motors, not links placed by fiat
  EXPECT_TRUE(t.world().robot_dynamic());
  ExpectBulletFollowsFk(t, "panda_hand");
  ExpectBulletFollowsFk(t, "panda_link4");
}

TEST(Teleop, JointJogStopsAtTheLimit) {
  Teleop t(Model(), OneCube({0.5, 0.1}));
  const robot::Joint& j = Model().tree.position_joint(Model().arm[3]);
  ASSERT_TRUE(t.JogJoint(3, 10.0).ok);
  EXPECT_NEAR(Model().ArmPositions(t.q_commanded())[3], j.upper, 1e-12);
  EXPECT_NEAR(t.q_arm()[3], j.upper, kTrack_rad);
  const MoveResult again = t.JogJoint(3, 0.1);
  EXPECT_FALSE(again.ok);
  EXPECT_NE(again.reason.find("limit"), std::string::npos) << again.reason;
  EXPECT_EQ(again.steps, 0);
  EXPECT_NEAR(Model().ArmPositions(t.q_commanded())[3], j.upper, 1e-12);
  EXPECT_THROW(t.JogJoint(7, 0.1), Error);
}

TEST(Teleop, CartesianJogMovesTheToolAsFkSays) {
  Teleop t(Model(), OneCube({0.5, 0.1}));
  GoTopDown(t, 0.45, -0.05, 0.20);
  const Eigen::Isometry3d X0 = t.ToolPose();
  ASSERT_TRUE(t.JogTool(Eigen::Vector3d(0.02, -0.01, 0.03), 0.0).ok);
  const Eigen::Isometry3d X1 = t.ToolPose();
  EXPECT_LT((X1.translation() - X0.translation() - Eigen::Vector3d(0.02, -0.01, 0.03)).norm(), kTool_m);
  EXPECT_LT(Eigen::AngleAxisd(X0.linear().transpose() * X1.linear()).angle(), 1e-3);
  // yaw about world z: the tool still points down
  ASSERT_TRUE(t.JogTool(Eigen::Vector3d::Zero(), 0.3).ok);
  const Eigen::Isometry3d X2 = t.ToolPose();
  EXPECT_LT((X2.translation() - X1.translation()).norm(), kTool_m);
  EXPECT_LT((X2.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-3);
  const double yaw = std::atan2(X2.linear()(1, 0), X2.linear()(0, 0)) - std::atan2(X1.linear()(1, 0), X1.linear()(0, 0));
  EXPECT_NEAR(std::remainder(yaw, 2 * M_PI), 0.3, 1e-3);
  EXPECT_TRUE(X2.isApprox(Model().ToolPose(t.q())));
  ExpectBulletFollowsFk(t, "panda_hand");
  ExpectBulletFollowsFk(t, "panda_leftfinger");
  // out of reach: refused, nothing moved
  const Eigen::VectorXd q = t.q();
  const MoveResult far = t.JogTool(Eigen::Vector3d(3.0, 0, 0), 0.0);
  EXPECT_FALSE(far.ok);
  EXPECT_EQ(far.steps, 0);
  EXPECT_EQ(t.q(), q);
}

// open, over the cube at (x, 0) and down until the tool centre is at the cube's centre
void DownOverCube(Teleop& t, double x) {
  ASSERT_TRUE(t.Open().ok);
  GoTopDown(t, x, 0.0, 0.10);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(t.JogTool(Eigen::Vector3d(0, 0, -0.025), 0.0).ok);
}

// the tool by dz in n jogs; the results
std::vector<MoveResult> Lift(Teleop& t, double dz_m, int n) {
  std::vector<MoveResult> out;
  for (int k = 0; k < n; ++k) out.push_back(t.JogTool(Eigen::Vector3d(0, 0, dz_m / n), 0.0));
  return out;
}

TEST(Teleop, AGraspHoldsTheCubeByFrictionAndReleaseLetsItFall) {
  Teleop t(Model(), OneCube({0.5, 0.0}));
  ASSERT_TRUE(t.Open().ok);
  GoTopDown(t, 0.5, 0.0, 0.10);
  // nothing between the fingers up here: refused before the hand moves
  EXPECT_FALSE(t.CubeBetweenFingers());
  const Eigen::VectorXd q_up = t.q();
  const MoveResult air = t.Grasp();
  EXPECT_FALSE(air.ok);
  EXPECT_NE(air.reason.find("no cube"), std::string::npos) << air.reason;
  EXPECT_EQ(air.steps, 0);
  EXPECT_EQ(t.q(), q_up);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(t.JogTool(Eigen::Vector3d(0, 0, -0.025), 0.0).ok);
  ASSERT_EQ(t.CubeBetweenFingers().value_or(""), "block_0");
  const Eigen::Isometry3d X_before = t.world().BodyPose("block_0");
  const MoveResult g = t.Grasp();
  ASSERT_TRUE(g.ok) << g.reason;
  ASSERT_TRUE(t.held());
  EXPECT_EQ(t.held()->block, "block_0");
  // held by the pads alone: no constraint ties the cube to the hand (a dynamic robot cannot attach)
  EXPECT_FALSE(t.world().IsAttached("block_0"));
  EXPECT_THROW(t.world().Attach("block_0", Model().tool_link, Eigen::Isometry3d::Identity()), Error);
  // the fingers stopped on the cube's faces (2.5 cm each), not inside it
  EXPECT_NEAR(t.finger_m(), 0.025, 1e-3);
  EXPECT_LT((t.world().BodyPose("block_0").translation() - X_before.translation()).norm(), 2e-3);
  // lift 5 cm and carry 5 cm: the cube comes along, keeping its pose in the hand
  const Eigen::Isometry3d X_TB_grasp = t.held()->X_TB;
  for (const MoveResult& r : Lift(t, 0.05, 2)) ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_NEAR(t.world().BodyPose("block_0").translation().z(), X_before.translation().z() + 0.05, 3e-3);
  ASSERT_TRUE(t.JogTool(Eigen::Vector3d(0, 0.05, 0), 0.0).ok);
  const Eigen::Isometry3d X_TB = t.ToolPose().inverse() * t.world().BodyPose("block_0");
  EXPECT_LT((X_TB.translation() - X_TB_grasp.translation()).norm(), 2e-3);
  const Eigen::Vector3d p_up = t.world().BodyPose("block_0").translation();
  EXPECT_NEAR(p_up.z(), X_before.translation().z() + 0.05, 3e-3);
  EXPECT_NEAR(p_up.y(), 0.05, 3e-3);
  EXPECT_FALSE(t.SetGripper(0.04).ok);  // release it first
  // set it down 5 cm from where it was (1 mm above the floor) and release: it falls and rests there
  for (const MoveResult& r : Lift(t, -0.049, 2)) ASSERT_TRUE(r.ok) << r.reason;
  const MoveResult rel = t.Release();
  ASSERT_TRUE(rel.ok) << rel.reason;
  EXPECT_FALSE(t.held());
  EXPECT_NEAR(t.finger_m(), t.options().open_finger_m, 1e-3);
  EXPECT_LT(t.world().FastestBodySpeed(), 1e-3);
  const Eigen::Vector3d p_down = t.world().BodyPose("block_0").translation();
  EXPECT_NEAR(p_down.z(), 0.025, 1e-3);
  EXPECT_NEAR(p_down.y(), 0.05, 3e-3);
  EXPECT_NEAR(p_down.x(), 0.5, 3e-3);
  EXPECT_FALSE(t.Release().ok);
}

TEST(Teleop, AHeavySlipperyCubeSlipsOutOfTheHandAndTheResultSaysSo) {
  // 3 kg between pads of friction 1 x 0.1: 2 x 0.1 x 70 N = 14 N hold 29 N of weight
  scene::Scene s = OneCube({0.5, 0.0});
  s.blocks[0].mass_kg = 3.0;
  s.blocks[0].friction = 0.1;
  Teleop t(Model(), s);
  DownOverCube(t, 0.5);
  const MoveResult g = t.Grasp();
  ASSERT_TRUE(g.ok) << g.reason;
  const double z0 = t.world().BodyPose("block_0").translation().z();
  std::string failure;
  for (const MoveResult& r : Lift(t, 0.05, 2)) {
    if (!r.ok && failure.empty()) failure = r.reason;
  }
  EXPECT_TRUE(failure.rfind("slip: ", 0) == 0 || failure.rfind("dropped: ", 0) == 0) << "'" << failure << "'";
  // the hand rose 5 cm, the cube did not rise with it
  EXPECT_LT(t.world().BodyPose("block_0").translation().z(), z0 + 0.05 - 0.005);
}

TEST(Teleop, ASnapshotTakenWhileHoldingRebuildsAHandThatHoldsTheCube) {
  Teleop a(Model(), OneCube({0.5, 0.0}));
  DownOverCube(a, 0.5);
  ASSERT_TRUE(a.Grasp().ok);
  for (const MoveResult& r : Lift(a, 0.025, 1)) ASSERT_TRUE(r.ok) << r.reason;
  const nlohmann::json held = ToJson(a.State());
  ASSERT_FALSE(held["held"].is_null());
  // rebuilt: the fingers at their opening, squeezing the cube, nothing attached
  auto lifted = [&](Teleop& b) {
    EXPECT_EQ(b.held().value_or(Held{}).block, "block_0");
    EXPECT_FALSE(b.world().IsAttached("block_0"));
    const double z0 = b.world().BodyPose("block_0").translation().z();
    for (const MoveResult& r : Lift(b, 0.05, 2)) EXPECT_TRUE(r.ok) << r.reason;
    EXPECT_NEAR(b.finger_m(), 0.025, 1e-3);
    EXPECT_NEAR(b.world().BodyPose("block_0").translation().z(), z0 + 0.05, 2e-3);
    return b.State();
  };
  Teleop b(Model(), SnapshotFromJson(held, "held"));
  EXPECT_TRUE(Compare(b.State(), a.State()).Within(0.0, 0.0, 0.0));  // not stepped yet: the snapshot
  const Snapshot sb = lifted(b);
  // the same calls on the same snapshot give the same state
  Teleop c(Model(), SnapshotFromJson(held, "held"));
  EXPECT_TRUE(Compare(lifted(c), sb).Within(0.0, 0.0, 0.0));
  // a snapshot that says the hand holds a cube its fingers are nowhere near is refused
  nlohmann::json far = held;
  far["scene"]["blocks"][0]["pose"]["p_m"] = {0.5, 0.15, 0.025};
  try {
    Teleop d(Model(), SnapshotFromJson(far, "far"));
    ADD_FAILURE() << "built";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grasp_missed"), std::string::npos) << e.what();
  }
}

TEST(Teleop, AHandPressedIntoTheFloorStopsWithTheFailureAndRecovers) {
  Teleop t(Model(), OneCube({0.5, 0.1}));
  ASSERT_TRUE(t.Close().ok);
  GoTopDown(t, 0.45, -0.08, 0.03);
  // 4 cm down: the fingertips meet the floor
  const MoveResult r = t.JogTool(Eigen::Vector3d(0, 0, -0.04), 0.0);
  EXPECT_FALSE(r.ok);
  // the collision reflex (measured: 73 N over 50 ms against the 60 N of the teleop's threshold)
  EXPECT_EQ(r.reason.rfind("force_limit: ", 0), 0u) << r.reason;
  EXPECT_NE(r.reason.find("floor"), std::string::npos) << r.reason;
  EXPECT_GT(r.steps, 0);
  // the robot stopped where it was and takes the next command
  const MoveResult up = t.JogTool(Eigen::Vector3d(0, 0, 0.05), 0.0);
  EXPECT_TRUE(up.ok) << up.reason;
  EXPECT_GT(t.ToolPose().translation().z(), 0.05);
}

TEST(Teleop, ClosingStopsOnACubeBetweenTheFingers) {
  Teleop t(Model(), OneCube({0.5, 0.0}));
  ASSERT_TRUE(t.Open().ok);
  GoTopDown(t, 0.5, 0.0, 0.05);
  for (int k = 0; k < 2; ++k) ASSERT_TRUE(t.JogTool(Eigen::Vector3d(0, 0, -0.0125), 0.0).ok);
  const MoveResult closed = t.Close();
  ASSERT_TRUE(closed.ok) << closed.reason;
  EXPECT_NEAR(t.finger_m(), 0.025, 1e-3);
  EXPECT_FALSE(t.held());  // closing alone holds nothing
  ASSERT_TRUE(t.Grasp().ok);
  EXPECT_TRUE(t.held());
}

TEST(Teleop, TheArmPushesCubesInBullet) {
  Teleop t(Model(), OneCube({0.5, 0.0}));
  ASSERT_TRUE(t.Close().ok);
  GoTopDown(t, 0.5, -0.08, 0.10);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(t.JogTool(Eigen::Vector3d(0, 0, -0.025), 0.0).ok);
  const Eigen::Vector3d p0 = t.world().BodyPose("block_0").translation();
  // sweep 8 cm along +y through where the cube stands
  for (int k = 0; k < 8; ++k) {
    const MoveResult r = t.JogTool(Eigen::Vector3d(0, 0.01, 0), 0.0);
    ASSERT_TRUE(r.ok) << r.reason;
  }
  const Eigen::Vector3d p1 = t.world().BodyPose("block_0").translation();
  EXPECT_GT(p1.y() - p0.y(), 0.02) << "the cube did not move";
  EXPECT_FALSE(t.held());
}

TEST(Teleop, SameCallsFromTheSameSnapshotGiveTheSameState) {
  auto run = [](Teleop& t) {
    ASSERT_TRUE(t.Open().ok);
    GoTopDown(t, 0.5, 0.0, 0.10);
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(t.JogTool(Eigen::Vector3d(0, 0, -0.025), 0.1).ok);
    ASSERT_TRUE(t.Grasp().ok);
    ASSERT_TRUE(t.JogJoint(0, 0.2).ok);
    ASSERT_TRUE(t.Release().ok);
    ASSERT_TRUE(t.Wait(10).ok);
  };
  Teleop a(Model(), OneCube({0.5, 0.0}));
  ASSERT_TRUE(a.JogJoint(1, 0.05).ok);
  a.Rebase();
  const nlohmann::json start = ToJson(a.State());
  run(a);
  Teleop b(Model(), SnapshotFromJson(start, "start"));
  run(b);
  const SnapshotDifference d = Compare(a.State(), b.State());
  EXPECT_TRUE(d.Within(0.0, 0.0, 0.0)) << d.worst << " " << d.position_m << " " << d.rotation_rad;
  EXPECT_GT(a.State().time_s, 0.0);
  EXPECT_EQ(a.State().time_s, b.State().time_s);
}

TEST(Teleop, SnapshotRoundTripsAndBadFieldsAreNamed) {
  Teleop t(Model(), OneCube({0.5, 0.0}));
  const Snapshot s = t.State();
  const Snapshot back = SnapshotFromJson(ToJson(s), "x");
  EXPECT_TRUE(Compare(s, back).Within(0.0, 0.0, 0.0));
  nlohmann::json j = ToJson(s);
  j["held"] = {{"block", "block_9"}, {"X_TB", {{"p_m", {0, 0, 0}}, {"q_wxyz", {1, 0, 0, 0}}}}};
  try {
    SnapshotFromJson(j, "snap.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("snap.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("held.block"), std::string::npos) << e.what();
  }
  j = ToJson(s);
  j["q_rad"] = "no";
  EXPECT_THROW(SnapshotFromJson(j, "snap.json"), Error);
  // a wrong number of joint positions
  j = ToJson(s);
  j["q_rad"] = {0.0, 1.0};
  EXPECT_THROW(Teleop(Model(), SnapshotFromJson(j, "snap.json")), Error);
}

}  // namespace
}  // namespace pushtamp::teleop
