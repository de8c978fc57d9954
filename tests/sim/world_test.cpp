#include "engine/sim/world.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/common/rotation.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene_generators.h"

namespace pushtamp::sim {
namespace {

const robot::RobotModel& Panda() {
  static const robot::RobotModel m = robot::RobotModel::LoadDefault();
  return m;
}

Eigen::VectorXd StartQ(const scene::Scene& s) {
  return Panda().FullPositions(Eigen::Map<const Eigen::VectorXd>(s.robot.q_rad.data(), 7), s.robot.finger_m);
}

TEST(World, InterlockSceneRestsWithoutPenetrationAndStaysPut) {
  for (std::uint64_t seed : {0u, 1u, 2u}) {
    scene::Scene s = scene::GenerateInterlock(8, seed, scene::DefaultGeneratorConfig());
    const scene::Scene before = s;
    World world(s, &Panda().tree);
    world.SetRobotPositions(StartQ(s));
    EXPECT_TRUE(world.Contacts(-0.001).empty()) << "seed " << seed;
    world.Step(240);  // one second at 240 Hz
    EXPECT_NEAR(world.time_s(), 1.0, 1e-9);
    EXPECT_TRUE(world.Contacts(-0.001).empty()) << "seed " << seed;
    world.ReadBack(s);
    for (size_t i = 0; i < s.blocks.size(); ++i) {
      EXPECT_LE((s.blocks[i].p_WB - before.blocks[i].p_WB).norm(), 1e-3) << s.blocks[i].name;
      EXPECT_TRUE(scene::FootprintInsideBin(s.blocks[i], s.bin, 0.0)) << s.blocks[i].name;
    }
    for (size_t i = 0; i < s.walls.size(); ++i) {
      EXPECT_LE((s.walls[i].p_WB - before.walls[i].p_WB).norm(), 1e-3) << s.walls[i].name;
    }
  }
}

TEST(World, SettleStopsWhenQuiet) {
  scene::Scene s = scene::GenerateUniform(5, 4, scene::DefaultGeneratorConfig());
  World world(s, nullptr);
  const SettleResult r = world.Settle(2.0);
  EXPECT_TRUE(r.settled);
  EXPECT_LT(r.simulated_s, 2.0);
  EXPECT_LT(r.max_speed_mps, 1e-3);
}

TEST(World, DroppedBlockFallsOntoTheFloor) {
  scene::Scene s = scene::GenerateUniform(1, 0, scene::DefaultGeneratorConfig());
  s.blocks[0].p_WB.z() = 0.10;
  World world(s, nullptr);
  EXPECT_TRUE(world.Settle(3.0).settled);
  world.ReadBack(s);
  EXPECT_NEAR(s.blocks[0].p_WB.z(), 0.025, 1e-3);
}

TEST(World, RobotAtStartTouchesNothingButReachingIntoABlockDoes) {
  scene::Scene s = scene::GenerateInterlock(5, 3, scene::DefaultGeneratorConfig());
  World world(s, &Panda().tree);
  EXPECT_TRUE(world.RobotContactsAt(StartQ(s)).empty());

  // put the closed fingers into the middle of block_0
  const robot::InverseKinematics ik(Panda().tree, Panda().base_link, Panda().tool_link);
  const scene::Box& b = s.blocks[0];
  robot::IkOptions options;
  const robot::IkResult r = ik.Solve(TopDownPose(b.p_WB, 0.3), StartQ(s), options);
  ASSERT_TRUE(r.success);
  Eigen::VectorXd q = r.q;
  q[Panda().finger] = 0.0;
  const std::vector<Contact> contacts = world.RobotContactsAt(q);
  ASSERT_FALSE(contacts.empty());
  bool finger_in_block = false;
  for (const Contact& c : contacts) {
    EXPECT_LT(c.distance_m, 0.0);
    if (c.body_b == "block_0" || c.body_a == "block_0") finger_in_block = true;
  }
  EXPECT_TRUE(finger_in_block);
}

TEST(World, ASceneStartedAsleepStaysExactlyPutUntilTheRobotTouchesIt) {
  scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  s.blocks = scene::GenerateUniform(1, 0, scene::DefaultGeneratorConfig()).blocks;
  s.blocks[0].set_X_WB(PoseFromXyzYaw({0.50, 0.0, 0.025}, 0.0));
  WorldOptions options;
  options.start_asleep = true;
  World world(s, &Panda().tree, options);
  world.SetRobotPositions(StartQ(s));
  world.Step(240);
  scene::Scene after = s;
  world.ReadBack(after);
  // exactly where they were, up to bullet's scalar precision (awake, they drift by ~0.06 mm)
  for (size_t i = 0; i < s.walls.size(); ++i) EXPECT_LE((after.walls[i].p_WB - s.walls[i].p_WB).norm(), 1e-6) << s.walls[i].name;
  EXPECT_LE((after.blocks[0].p_WB - s.blocks[0].p_WB).norm(), 1e-6);

  // the closed fingers at block mid-height sweep 8 cm along +x through where the block stands
  const robot::InverseKinematics ik(Panda().tree, Panda().base_link, Panda().tool_link);
  Eigen::VectorXd q = StartQ(s);
  q[Panda().finger] = 0.0;
  for (int k = 0; k <= 80; ++k) {
    const robot::IkResult r = ik.Solve(TopDownPose({0.42 + 0.001 * k, 0.0, 0.025}, 0.0), q, robot::IkOptions{});
    ASSERT_TRUE(r.success) << k;
    q = r.q;
    q[Panda().finger] = 0.0;
    if (k == 0) world.SetRobotPositions(q);
    world.MoveRobotTo(q);
    world.Step(2);
  }
  world.ReadBack(after);
  EXPECT_GT(after.blocks[0].p_WB.x() - s.blocks[0].p_WB.x(), 0.01);
  for (size_t i = 0; i < s.walls.size(); ++i) EXPECT_LE((after.walls[i].p_WB - s.walls[i].p_WB).norm(), 1e-3) << s.walls[i].name;
}

TEST(World, RayCastHitsTheTopOfABlock) {
  scene::Scene s = scene::GenerateUniform(3, 7, scene::DefaultGeneratorConfig());
  World world(s, nullptr);
  const Eigen::Vector3d p = s.blocks[1].p_WB;
  const auto hit = world.RayCast(p + Eigen::Vector3d(0, 0, 0.5), p - Eigen::Vector3d(0, 0, 0.5));
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->body, "block_1");
  EXPECT_NEAR(hit->p_W.z(), 0.05, 1e-4);
  const auto floor = world.RayCast({0.2, -0.4, 0.5}, {0.2, -0.4, -0.5});
  ASSERT_TRUE(floor.has_value());
  EXPECT_EQ(floor->body, "floor");
}

TEST(World, AttachedBlockFollowsTheToolCountsAsRobotAndFallsWhenDetached) {
  scene::Scene s = scene::GenerateUniform(1, 4, scene::DefaultGeneratorConfig());
  World world(s, &Panda().tree);
  const robot::InverseKinematics ik(Panda().tree, Panda().base_link, Panda().tool_link);
  const scene::Box& b = s.blocks[0];
  robot::IkOptions options;
  const robot::IkResult r = ik.Solve(TopDownPose(b.p_WB, 0.0), StartQ(s), options);
  ASSERT_TRUE(r.success);
  Eigen::VectorXd q = r.q;
  q[Panda().finger] = 0.03;  // open: the fingers clear the 5 cm cube
  world.SetRobotPositions(q);
  const Eigen::Isometry3d X_WT = Panda().tree.LinkPose(q, Panda().tool);
  const Eigen::Isometry3d X_TB = X_WT.inverse() * b.X_WB();
  world.Attach("block_0", Panda().tool_link, X_TB);
  EXPECT_TRUE(world.IsAttached("block_0"));
  EXPECT_THROW(world.Attach("block_0", Panda().tool_link, X_TB), Error);
  EXPECT_THROW(world.Attach("wall_x_min", Panda().tool_link, X_TB), Error);
  EXPECT_THROW(world.Attach("block_0", "no_such_link", X_TB), Error);
  // the held block sits on the floor: the floor contact counts, the open fingers around it do not
  const CollisionFilter floor_ignored = world.MakeCollisionFilter({"floor"}, {}, {});
  EXPECT_FALSE(world.RobotInCollision(floor_ignored));

  // lift by 10 cm: the block follows the tool exactly and gravity does not move it
  const robot::IkResult up = ik.Solve(TopDownPose(b.p_WB + Eigen::Vector3d(0, 0, 0.10), 0.0), q, options);
  ASSERT_TRUE(up.success);
  Eigen::VectorXd q_up = up.q;
  q_up[Panda().finger] = 0.03;
  world.SetRobotPositions(q_up);
  world.Step(24);
  EXPECT_NEAR(world.BodyPose("block_0").translation().z(), b.p_WB.z() + 0.10, 1e-6);
  EXPECT_FALSE(world.RobotInCollision(world.MakeCollisionFilter({}, {}, {})));

  // lowered into the far wall's place: the held block hits the wall and that counts for the robot
  const scene::Box& wall = s.walls[1];  // wall_x_max
  Eigen::Vector3d p_in_wall(wall.p_WB.x(), b.p_WB.y(), b.p_WB.z() + 0.035);
  const robot::IkResult at_wall = ik.Solve(TopDownPose(p_in_wall + Eigen::Vector3d(0, 0, 0.0), 0.0), q_up, options);
  ASSERT_TRUE(at_wall.success);
  Eigen::VectorXd q_wall = at_wall.q;
  q_wall[Panda().finger] = 0.03;
  world.SetRobotPositions(q_wall);
  bool held_hits_wall = false;
  for (const Contact& c : world.RobotContacts(world.MakeCollisionFilter({}, {}, {}))) {
    if ((c.body_a == "block_0" && c.body_b == wall.name) || (c.body_b == "block_0" && c.body_a == wall.name)) {
      held_hits_wall = true;
    }
  }
  EXPECT_TRUE(held_hits_wall);

  // released 10 cm up: it falls back to the floor
  world.SetRobotPositions(q_up);
  world.Detach("block_0");
  EXPECT_FALSE(world.IsAttached("block_0"));
  EXPECT_THROW(world.Detach("block_0"), Error);
  world.SetRobotPositions(StartQ(s));
  world.Settle(2.0);
  EXPECT_NEAR(world.BodyPose("block_0").translation().z(), 0.025, 2e-3);
}

TEST(World, UnknownBodyIsAnError) {
  World world(scene::GenerateUniform(1, 0, scene::DefaultGeneratorConfig()), nullptr);
  EXPECT_THROW(world.BodyPose("block_9"), Error);
  EXPECT_THROW(world.SetRobotPositions(Eigen::VectorXd::Zero(8)), Error);
}

}  // namespace
}  // namespace pushtamp::sim
