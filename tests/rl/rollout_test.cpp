#include "engine/rl/rollout.h"

#include <gtest/gtest.h>

namespace pushtamp::rl {
namespace {

TEST(Gae, MatchesHandComputedValues) {
  // 3 steps, 1 env, an episode ends after step 1 (index 1)
  RolloutBuffer b(3, 1, 1, 1, 0);
  b.rewards = {1.0F, 2.0F, 3.0F};
  b.values = {0.5F, 1.0F, 1.5F};
  b.dones = {0, 1, 0};
  const float last = 2.0F, g = 0.9F, l = 0.8F;
  ComputeGae(b, &last, g, l);
  const float d2 = 3.0F + g * last - 1.5F;        // bootstraps from last value
  const float d1 = 2.0F - 1.0F;                   // episode ended: no bootstrap
  const float d0 = 1.0F + g * 1.0F - 0.5F;
  const float a2 = d2, a1 = d1, a0 = d0 + g * l * a1;  // a1 does not see a2
  EXPECT_FLOAT_EQ(b.advantages[2], a2);
  EXPECT_FLOAT_EQ(b.advantages[1], a1);
  EXPECT_FLOAT_EQ(b.advantages[0], a0);
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(b.returns[i], b.advantages[i] + b.values[i]);
}

TEST(Gae, EnvironmentsAreIndependentAndLambdaOneGivesMonteCarlo) {
  // 4 steps x 2 envs, time-major; env 1 ends at t = 3 (its last step)
  RolloutBuffer b(4, 2, 1, 1, 0);
  b.rewards = {1, 10, 1, 10, 1, 10, 1, 10};
  b.values = {0, 0, 0, 0, 0, 0, 0, 0};
  b.dones = {0, 0, 0, 0, 0, 0, 0, 1};
  const float last[2] = {5.0F, 100.0F};
  ComputeGae(b, last, 0.5F, 1.0F);
  // env 0: discounted sum of rewards plus 0.5^4 * 5
  EXPECT_FLOAT_EQ(b.returns[0], 1 + 0.5F + 0.25F + 0.125F + 0.0625F * 5.0F);
  // env 1: terminal at the end, the last value 100 is ignored
  EXPECT_FLOAT_EQ(b.returns[1], 10 + 5 + 2.5F + 1.25F);
  EXPECT_FLOAT_EQ(b.returns[7], 10.0F);
}

}  // namespace
}  // namespace pushtamp::rl
