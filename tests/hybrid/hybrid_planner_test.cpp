#include "engine/hybrid/hybrid_planner.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/hybrid/hybrid_world.h"
#include "engine/perception/images.h"
#include "engine/pusher/heuristic_pusher.h"
#include "tests/pusher/pusher_fixture.h"

namespace pushtamp::hybrid {
namespace {

HybridWorld& World() {
  static HybridWorld world = HybridWorld::Default();
  return world;
}

TEST(HybridPlanner, InterlockWithTheHeuristicPusherEndsWithEveryCubeOnThePlate) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridPlanner planner(*World().oracle, &heuristic, HybridConfig{}, 1);
  planner.initialize(pusher::testing::Interlock2x2());
  EXPECT_EQ(planner.search(), StepStatus::SOLVED) << planner.outcome();
  EXPECT_GE(planner.pushes().size(), 1u);
  ASSERT_TRUE(planner.execution().has_value());
  // the simulator's word: every cube on the plate, no colliding sample
  EXPECT_EQ(planner.blocks_on_plate(), 4);
  EXPECT_EQ(planner.execution()->collisions, 0);
  // and the scene read back from bullet agrees: each footprint on the plate (2 mm tolerance), resting on it
  const scene::Box& plate = planner.scene().plate;
  for (const scene::Box& b : planner.scene().blocks) {
    EXPECT_TRUE(scene::FootprintOnPlate(b, plate, 0.002)) << b.name;
    EXPECT_NEAR(b.p_WB.z(), plate.p_WB.z() + plate.size_m.z() / 2 + b.size_m.z() / 2, 0.005) << b.name;
  }
}

TEST(HybridPlanner, SolvableSceneIsPickedWithoutAPush) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridPlanner planner(*World().oracle, &heuristic, HybridConfig{}, 1);
  planner.initialize(pusher::testing::OneBlock(0.5, 0.0));
  EXPECT_EQ(planner.search(), StepStatus::SOLVED);
  EXPECT_TRUE(planner.pushes().empty());
  EXPECT_EQ(planner.solves(), 1);
  EXPECT_EQ(planner.blocks_on_plate(), 1);
}

TEST(HybridPlanner, StagesRunInOrder) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridPlanner planner(*World().oracle, &heuristic, HybridConfig{}, 1);
  planner.initialize(pusher::testing::Interlock2x2());
  EXPECT_EQ(planner.stage(), Stage::kSolve);
  EXPECT_EQ(planner.step(), StepStatus::IN_PROGRESS);
  EXPECT_EQ(planner.stage(), Stage::kPropose);  // the interlock is unsolvable
  planner.step();
  EXPECT_EQ(planner.stage(), Stage::kPush);
  ASSERT_TRUE(planner.chosen().has_value());
  EXPECT_FALSE(planner.proposals().empty());
  planner.step();
  EXPECT_EQ(planner.pushes().size(), 1u);
  EXPECT_TRUE(planner.stage() == Stage::kSolve || planner.stage() == Stage::kPropose);
}

// the closed loop of a robot: the push as executed is kept, and a re-observed scene replaces
// the simulated outcome; the next solve works on it (a spread cube: solvable at once)
TEST(HybridPlanner, ReobserveReplacesThePushedSceneForTheNextSolve) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridConfig config;
  config.execute = false;
  HybridPlanner planner(*World().oracle, &heuristic, config, 1);
  EXPECT_THROW(planner.Reobserve(pusher::testing::OneBlock(0.5, 0.0)), Error);
  planner.initialize(pusher::testing::Interlock2x2());
  EXPECT_FALSE(planner.last_push().has_value());
  planner.step();  // solve: unsolvable
  planner.step();  // propose
  planner.step();  // push, in bullet
  ASSERT_EQ(planner.pushes().size(), 1u);
  ASSERT_TRUE(planner.last_push().has_value());
  EXPECT_EQ(planner.last_push()->valid(), planner.pushes().back().valid);
  if (planner.last_push()->valid_i) {
    EXPECT_FALSE(planner.last_push()->trajectory.empty());
  }
  const scene::Scene seen = pusher::testing::OneBlock(0.5, 0.0);
  planner.Reobserve(seen);
  ASSERT_EQ(planner.scene().blocks.size(), 1u);
  EXPECT_EQ(planner.scene().blocks[0].p_WB, seen.blocks[0].p_WB);
  EXPECT_EQ(perception::ImageDifferenceL2(planner.observation().objects, World().oracle->Observe(seen).objects), 0.0);
  // a valid push goes on to solve the scene given; an invalid one proposes again first
  while (planner.step() == StepStatus::IN_PROGRESS) {
  }
  EXPECT_EQ(planner.status(), StepStatus::SOLVED) << planner.outcome();
  EXPECT_EQ(planner.last_solve().steps.size(), 2u);  // pick and place of the one cube
}

TEST(HybridPlanner, TooSmallABudgetIsATimeoutNotASuccess) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridConfig config;
  config.budget_s = 1e-6;
  HybridPlanner planner(*World().oracle, &heuristic, config, 1);
  planner.initialize(pusher::testing::OneBlock(0.5, 0.0));
  EXPECT_EQ(planner.search(), StepStatus::TIMEOUT);
  EXPECT_EQ(planner.blocks_on_plate(), 0);
}

// the workstation steps stage by stage with pauses between: only time inside the planner's
// calls counts against the budget, so a pause spends none of it
TEST(HybridPlanner, PausesBetweenStepsDoNotSpendTheBudget) {
  pusher::HeuristicPusher heuristic(pusher::PusherGeometry::Default());
  HybridPlanner planner(*World().oracle, &heuristic, HybridConfig{}, 1);
  planner.initialize(pusher::testing::Interlock2x2());
  ASSERT_EQ(planner.step(), StepStatus::IN_PROGRESS);  // the first solve
  const double after_solve = planner.elapsed_s();
  EXPECT_GT(after_solve, 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(planner.elapsed_s(), after_solve);
  planner.step();  // the proposal: its time counts
  EXPECT_GT(planner.elapsed_s(), after_solve);
  // between initialize() and the first step too
  HybridPlanner paused(*World().oracle, &heuristic, HybridConfig{}, 1);
  paused.initialize(pusher::testing::OneBlock(0.5, 0.0));
  const double before_pause = paused.elapsed_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(paused.elapsed_s(), before_pause);
}

TEST(HybridPlanner, TheSolverAloneFailsOnAnInterlock) {
  HybridPlanner planner(*World().oracle, nullptr, HybridConfig{}, 1);
  planner.initialize(pusher::testing::Interlock2x2());
  EXPECT_EQ(planner.search(), StepStatus::FAILED);
  EXPECT_TRUE(planner.pushes().empty());
  EXPECT_FALSE(planner.execution().has_value());
}

TEST(HybridPlanner, BadSettingsAndStepBeforeInitializeAreErrors) {
  HybridConfig config;
  config.budget_s = 0;
  EXPECT_THROW(HybridPlanner(*World().oracle, nullptr, config, 1), Error);
  HybridPlanner planner(*World().oracle, nullptr, HybridConfig{}, 1);
  EXPECT_THROW(planner.step(), Error);
}

}  // namespace
}  // namespace pushtamp::hybrid
