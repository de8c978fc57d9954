#include "engine/hybrid/hybrid_world.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/perception/cube_estimator.h"

namespace pushtamp::hybrid {
namespace {

// planning on estimates, the finger and sweep clearances grow by the estimator's error; nothing
// else changes
TEST(HybridWorld, PlanningOnDepthEstimatesKeepsThePerceptionClearanceMoreClear) {
  const tamp::TampConfig truth = tamp::DefaultTampConfig();
  const tamp::TampConfig seen = WithPerceptionClearance(truth, 0.0016);
  EXPECT_DOUBLE_EQ(seen.finger_clearance_m, truth.finger_clearance_m + 0.0016);
  EXPECT_DOUBLE_EQ(seen.grasp_sweep_clearance_m, truth.grasp_sweep_clearance_m + 0.0016);
  EXPECT_EQ(seen.min_pad_overlap_m, truth.min_pad_overlap_m);
  EXPECT_EQ(seen.time_limit_s, truth.time_limit_s);
  EXPECT_THROW(WithPerceptionClearance(truth, -0.001), Error);
  // the lift rule's gap and peel grow by their own clearance; with the rule off they stay off
  const tamp::TampConfig lifted = WithPerceptionClearance(truth, 0.0, 0.001);
  EXPECT_DOUBLE_EQ(lifted.lift_press_gap_m, truth.lift_press_gap_m + 0.001);
  EXPECT_DOUBLE_EQ(lifted.peel_distance_m, truth.peel_distance_m + 0.001);
  tamp::TampConfig off = truth;
  off.lift_press_gap_m = 0.0;
  EXPECT_DOUBLE_EQ(WithPerceptionClearance(off, 0.0, 0.001).lift_press_gap_m, 0.0);
  EXPECT_THROW(WithPerceptionClearance(truth, 0.0, -0.001), Error);

  // a depth run's solver gets the shipped clearance (0 since measured: docs/hybrid.md), a truth
  // run's none
  const double shipped_m = perception::DefaultCubeEstimatorConfig().planning_clearance_m;
  EXPECT_GE(shipped_m, 0.0);
  const HybridWorld depth = HybridWorld::Observing("depth");
  EXPECT_DOUBLE_EQ(depth.solver->config().finger_clearance_m, truth.finger_clearance_m + shipped_m);
  EXPECT_DOUBLE_EQ(depth.solver->config().grasp_sweep_clearance_m, truth.grasp_sweep_clearance_m + shipped_m);
  EXPECT_DOUBLE_EQ(depth.solver->config().lift_press_gap_m,
                   truth.lift_press_gap_m + perception::DefaultCubeEstimatorConfig().lift_press_clearance_m);
  EXPECT_THROW(HybridWorld::Observing("lidar"), Error);
}

}  // namespace
}  // namespace pushtamp::hybrid
