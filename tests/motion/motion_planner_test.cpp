#include "engine/motion/motion_planner.h"

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "tests/motion/motion_fixture.h"

namespace pushtamp::motion {
namespace {

// every configuration at `resolution` along the path passes the full check
void ExpectPathValid(MotionFixture& f, const std::vector<Eigen::VectorXd>& path, double resolution) {
  const Eigen::VectorXd lo = f.model.tree.LowerLimits(), hi = f.model.tree.UpperLimits();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    EXPECT_TRUE(f.checker.SegmentValid(path[i], path[i + 1], resolution)) << "segment " << i;
    for (int k = 0; k < path[i].size(); ++k) {
      EXPECT_GE(path[i][k], lo[k]);
      EXPECT_LE(path[i][k], hi[k]);
    }
  }
}

TEST(RobotCollisionChecker, SelfPairsSkipNeighboursAndTheStartIsFree) {
  MotionFixture f;
  for (const auto& [a, b] : f.checker.self_pairs()) {
    EXPECT_FALSE((a == "panda_link6" && b == "panda_link7") || (a == "panda_link7" && b == "panda_hand")) << a << b;
    EXPECT_FALSE(a == "panda_leftfinger" && b == "panda_rightfinger");
  }
  bool has_far_pair = false;
  for (const auto& [a, b] : f.checker.self_pairs()) has_far_pair |= (a == "panda_link2" && b == "panda_hand");
  EXPECT_TRUE(has_far_pair);
  EXPECT_TRUE(f.checker.Valid(f.q_start));
}

TEST(RobotCollisionChecker, FoldedArmCollidesWithItself) {
  MotionFixture f;
  // elbow folded flat and the wrist turned back towards the base: the hand meets the upper arm
  Eigen::VectorXd q = f.model.FullPositions((Eigen::VectorXd(7) << 0, 0.3, 0, -3.0, 0, 3.7, 0).finished(), 0.0);
  f.world.SetRobotPositions(q);
  const auto contacts = f.checker.Contacts(q);
  EXPECT_FALSE(f.checker.Valid(q));
  EXPECT_FALSE(contacts.empty());
}

TEST(MotionPlanner, StraightSegmentIsReturnedDirectly) {
  MotionFixture f;
  const Eigen::VectorXd goal = f.Reach({0.45, -0.1, 0.2});
  ASSERT_EQ(goal.size(), f.q_start.size());
  MotionPlanner planner(f.checker, f.config);
  const PlanResult r = planner.Plan(f.q_start, goal);
  ASSERT_TRUE(r.solved) << r.status;
  EXPECT_EQ(r.status, "direct");
  EXPECT_EQ(r.path.size(), 2u);
}

// from low outside the bin to low inside it: the straight joint path goes through a wall
TEST(MotionPlanner, PlansOverTheWallAndThePathHoldsAtFourTimesFinerResolution) {
  MotionFixture f;
  const Eigen::VectorXd outside = f.Reach({0.50, -0.32, 0.04}, M_PI / 2);
  const Eigen::VectorXd inside = f.Reach({0.42, -0.12, 0.04}, M_PI / 2);
  ASSERT_GT(outside.size(), 0);
  ASSERT_GT(inside.size(), 0);
  ASSERT_FALSE(f.checker.SegmentValid(outside, inside, f.config.validity_resolution_rad));
  for (const std::string name : {"RRTConnect", "PRM"}) {
    MotionConfig config = f.config;
    config.planner = name;
    config.time_limit_s = 1.0;
    MotionPlanner planner(f.checker, config);
    const PlanResult r = planner.Plan(outside, inside);
    ASSERT_TRUE(r.solved) << name << ": " << r.status;
    EXPECT_EQ(r.status, "planned");
    EXPECT_TRUE(r.path.front().isApprox(outside));
    EXPECT_TRUE(r.path.back().isApprox(inside));
    ExpectPathValid(f, r.path, config.validity_resolution_rad / 4);
  }
}

TEST(MotionPlanner, SameSeedSamePath) {
  MotionFixture f;
  const Eigen::VectorXd outside = f.Reach({0.50, -0.32, 0.04}, M_PI / 2);
  const Eigen::VectorXd inside = f.Reach({0.42, -0.12, 0.04}, M_PI / 2);
  MotionPlanner planner(f.checker, f.config);
  const PlanResult a = planner.Plan(outside, inside), b = planner.Plan(outside, inside);
  ASSERT_TRUE(a.solved && b.solved);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]);
}

TEST(MotionPlanner, ACheckBudgetStopsOmplTheSameWayWithTheOtherCoreBusy) {
  MotionFixture f;
  const Eigen::VectorXd outside = f.Reach({0.50, -0.32, 0.04}, M_PI / 2);
  const Eigen::VectorXd inside = f.Reach({0.42, -0.12, 0.04}, M_PI / 2);
  MotionConfig config = f.config;
  config.time_limit_s = 1e6;  // only a cap: the budget decides
  config.max_validity_checks = 20000;
  MotionConfig tiny = config;
  tiny.max_validity_checks = 1;
  MotionPlanner planner(f.checker, config), starved(f.checker, tiny);
  const PlanResult quiet = planner.Plan(outside, inside), quiet_starved = starved.Plan(outside, inside);
  std::atomic<bool> stop{false};
  std::thread busy([&] {
    volatile long long n = 0;
    while (!stop.load(std::memory_order_relaxed)) n = n + 1;
  });
  const PlanResult loaded = planner.Plan(outside, inside), loaded_starved = starved.Plan(outside, inside);
  stop = true;
  busy.join();
  ASSERT_TRUE(quiet.solved && loaded.solved) << quiet.status << " / " << loaded.status;
  ASSERT_EQ(quiet.path.size(), loaded.path.size());
  for (size_t i = 0; i < quiet.path.size(); ++i) EXPECT_EQ(quiet.path[i], loaded.path[i]);
  // one check is not enough, and the answer says so (not the time cap)
  EXPECT_FALSE(quiet_starved.solved);
  EXPECT_FALSE(loaded_starved.solved);
  EXPECT_FALSE(quiet_starved.hit_time_limit);
  EXPECT_NE(quiet_starved.status.find("validity checks"), std::string::npos) << quiet_starved.status;
  // a cap that ends the search first is reported as such
  MotionConfig capped = config;
  capped.time_limit_s = 1e-9;
  MotionPlanner cut(f.checker, capped);
  const PlanResult c = cut.Plan(outside, inside);
  EXPECT_FALSE(c.solved);
  EXPECT_TRUE(c.hit_time_limit) << c.status;
}

TEST(MotionPlanner, CollidingGoalFailsWithAReason) {
  MotionFixture f;
  robot::IkOptions options;
  const robot::IkResult in_block = f.ik.Solve(TopDownPose(f.scene.blocks[0].p_WB, 0.0), f.q_start, options);
  ASSERT_TRUE(in_block.success);
  MotionPlanner planner(f.checker, f.config);
  const PlanResult r = planner.Plan(f.q_start, in_block.q);
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.status, "the goal configuration is in collision");
}

}  // namespace
}  // namespace pushtamp::motion
