#include "engine/rl/vec_env.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/rl/cartpole.h"
#include "engine/rl/gridpush.h"

namespace pushtamp::rl {
namespace {

std::vector<float> RunCartPoles(int threads, int steps, std::vector<EpisodeInfo>* episodes) {
  CartPoleParams p;
  p.max_steps = 20;
  VecEnv v([p] { return std::make_unique<CartPole>(p); }, 5, threads);
  v.seed(7);
  std::vector<int> actions(5);
  std::vector<float> trace;
  for (int t = 0; t < steps; ++t) {
    for (int e = 0; e < 5; ++e) actions[e] = (t * 3 + e) % 2;
    v.step(actions.data());
    trace.insert(trace.end(), v.obs(), v.obs() + 20);
    auto f = v.take_finished();
    episodes->insert(episodes->end(), f.begin(), f.end());
  }
  return trace;
}

TEST(VecEnv, ThreadCountDoesNotChangeResults) {
  std::vector<EpisodeInfo> e1, e3;
  const std::vector<float> a = RunCartPoles(1, 60, &e1), b = RunCartPoles(3, 60, &e3);
  EXPECT_EQ(a, b);
  ASSERT_EQ(e1.size(), e3.size());
  ASSERT_GT(e1.size(), 5U);
  for (size_t i = 0; i < e1.size(); ++i) {
    EXPECT_EQ(e1[i].length, e3[i].length);
    EXPECT_EQ(e1[i].env, e3[i].env);
  }
}

TEST(VecEnv, AutoResetKeepsTheFinalObservation) {
  CartPoleParams p;
  p.max_steps = 3;
  VecEnv v([p] { return std::make_unique<CartPole>(p); }, 2, 2);
  v.seed(1);
  const int actions[2] = {0, 1};
  v.step(actions);
  v.step(actions);
  std::vector<float> before(v.obs(), v.obs() + 8);
  v.step(actions);
  EXPECT_EQ(v.truncated()[0], 1);
  EXPECT_EQ(v.truncated()[1], 1);
  // the new episode starts near zero; the final observation continued from `before`
  EXPECT_LE(std::abs(v.obs()[1]), 0.05F);
  EXPECT_NEAR(v.final_obs(0)[0], before[0] + 0.02F * before[1], 1e-6);
  const auto f = v.take_finished();
  ASSERT_EQ(f.size(), 2U);
  EXPECT_EQ(f[0].length, 3);
  EXPECT_EQ(f[0].episode_return, 3.0F);
  EXPECT_TRUE(v.take_finished().empty());
}

TEST(VecEnv, SavedStateResumesExactly) {
  VecEnv a([] { return std::make_unique<GridPush>(); }, 3, 2);
  a.seed(3);
  std::vector<int> act(12, 0);
  a.step(act.data());
  VecEnv b([] { return std::make_unique<GridPush>(); }, 3, 1);
  b.load_state(a.save_state());
  for (int t = 0; t < 10; ++t) {
    for (int i = 0; i < 12; ++i) act[i] = (t + i) % 4;
    a.step(act.data());
    b.step(act.data());
    ASSERT_EQ(std::vector<float>(a.obs(), a.obs() + 3 * 288), std::vector<float>(b.obs(), b.obs() + 3 * 288));
    ASSERT_EQ(a.rewards(), b.rewards());
  }
  VecEnv c([] { return std::make_unique<CartPole>(); }, 3, 1);
  EXPECT_THROW(c.load_state(a.save_state()), Error);
}

TEST(VecEnv, WorkerErrorsReachTheCaller) {
  VecEnv v([] { return std::make_unique<GridPush>(); }, 4, 2);
  std::vector<int> act(16, 0);
  act[5] = 99;  // env 1, out of range
  EXPECT_THROW(v.step(act.data()), Error);
}

}  // namespace
}  // namespace pushtamp::rl
