#include "engine/rl/gridpush.h"

#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/common/error.h"

namespace pushtamp::rl {
namespace {

TEST(GridPush, SpecsMatchTheGrid) {
  GridPushParams p;
  p.rows = 3;
  p.cols = 5;
  p.cell_px = 2;
  GridPush env(p);
  EXPECT_EQ(env.obs_spec().shape, (std::vector<int64_t>{2, 6, 10}));
  EXPECT_EQ(env.action_spec().nvec, (std::vector<int>{5, 3, 5, 3}));
  EXPECT_EQ(env.action_spec().mask_size(), 16);
}

TEST(GridPush, ObservationPaintsMarkerAndGoal) {
  GridPush env;
  env.seed(5);
  const ObsSpec spec = env.obs_spec();
  std::vector<float> obs(static_cast<size_t>(spec.size()));
  env.observe(obs.data());
  const int h = static_cast<int>(spec.shape[1]), w = static_cast<int>(spec.shape[2]);
  float marker_sum = 0, goal_sum = 0;
  for (int i = 0; i < h * w; ++i) {
    marker_sum += obs[i];
    goal_sum += obs[h * w + i];
  }
  EXPECT_EQ(marker_sum, 9.0F);  // one 3 x 3 cell
  EXPECT_EQ(goal_sum, 9.0F);
  // the marker cell's centre pixel is lit in channel 0
  EXPECT_EQ(obs[(env.marker_row() * 3 + 1) * w + env.marker_col() * 3 + 1], 1.0F);
  EXPECT_EQ(obs[h * w + (env.goal_row() * 3 + 1) * w + env.goal_col() * 3 + 1], 1.0F);
  EXPECT_FALSE(env.marker_col() == env.goal_col() && env.marker_row() == env.goal_row());
}

TEST(GridPush, PushFromTheMarkerReachesTheGoal) {
  GridPush env;
  env.seed(11);
  const int a[4] = {env.marker_col(), env.marker_row(), env.goal_col(), env.goal_row()};
  const StepResult r = env.step(a);
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.reward, 1.0F);
}

TEST(GridPush, PushElsewhereDoesNothingAndCosts) {
  GridPush env;
  env.seed(11);
  const int mc = env.marker_col(), mr = env.marker_row();
  const int a[4] = {(mc + 1) % 4, mr, env.goal_col(), env.goal_row()};
  const StepResult r = env.step(a);
  EXPECT_FALSE(r.terminated);
  EXPECT_LT(r.reward, 0.0F);
  EXPECT_EQ(env.marker_col(), mc);
  EXPECT_EQ(env.marker_row(), mr);
}

TEST(GridPush, TruncatesAfterMaxSteps) {
  GridPush env;
  env.seed(2);
  StepResult r;
  for (int i = 0; i < 4; ++i) {
    const int a[4] = {(env.marker_col() + 1) % 4, env.marker_row(), 0, 0};
    r = env.step(a);
  }
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.success);
  const int bad[4] = {4, 0, 0, 0};
  env.reset();
  EXPECT_THROW(env.step(bad), Error);
}

TEST(GridPush, StartMaskAllowsOnlyTheMarkerCell) {
  GridPushParams p;
  p.mask_start = true;
  GridPush env(p);
  env.seed(4);
  ASSERT_TRUE(env.has_action_mask());
  std::vector<uint8_t> mask(16);
  env.action_mask(mask.data());
  for (int c = 0; c < 4; ++c) EXPECT_EQ(mask[c], c == env.marker_col() ? 1 : 0);
  for (int r = 0; r < 4; ++r) EXPECT_EQ(mask[4 + r], r == env.marker_row() ? 1 : 0);
  for (int i = 8; i < 16; ++i) EXPECT_EQ(mask[i], 1);
}

TEST(GridPush, SavedStateResumesExactly) {
  GridPush a;
  a.seed(8);
  GridPush b;
  b.load_state(a.save_state());
  for (int i = 0; i < 40; ++i) {
    const int act[4] = {a.marker_col(), a.marker_row(), i % 4, (i / 4) % 4};
    const StepResult ra = a.step(act), rb = b.step(act);
    ASSERT_EQ(ra.reward, rb.reward);
    if (ra.terminated || ra.truncated) {
      a.reset();
      b.reset();
    }
    ASSERT_EQ(a.goal_col(), b.goal_col());
    ASSERT_EQ(a.marker_row(), b.marker_row());
  }
}

// the generator part of a saved state (after marker, goal, steps and done)
std::string RngPart(const std::string& state) {
  std::istringstream s(state);
  std::string token, rest;
  for (int i = 0; i < 6; ++i) s >> token;
  std::getline(s, rest);
  return rest;
}

TEST(GridPush, AStateOutsideTheGridIsRefusedAndChangesNothing) {
  GridPushParams small;
  small.rows = 2;
  small.cols = 3;
  GridPush b(small);
  b.seed(3);
  const std::string before = b.save_state();
  const std::string rng = RngPart(before);
  EXPECT_THROW(b.load_state("3 0 1 1 0 0" + rng), Error);   // marker column outside 0..2
  EXPECT_THROW(b.load_state("0 0 1 2 0 0" + rng), Error);   // goal row outside 0..1
  EXPECT_THROW(b.load_state("0 -1 1 1 0 0" + rng), Error);
  EXPECT_THROW(b.load_state("0 0 1 1 -1 0" + rng), Error);  // negative step count
  EXPECT_THROW(b.load_state("0 0 1 1 0 0"), Error);         // no generator
  EXPECT_EQ(b.save_state(), before);
  b.load_state("2 0 1 1 4 0" + rng);
  EXPECT_EQ(b.marker_col(), 2);
  EXPECT_EQ(b.goal_row(), 1);
  EXPECT_EQ(RngPart(b.save_state()), rng);
}

TEST(GridPush, ObservationsLargerThan4096PixelsASideAreRefused) {
  GridPushParams p;
  p.rows = 100;
  p.cell_px = 41;
  EXPECT_THROW(GridPush{p}, Error);
  p.cell_px = 40;
  EXPECT_NO_THROW(GridPush{p});
}

}  // namespace
}  // namespace pushtamp::rl
