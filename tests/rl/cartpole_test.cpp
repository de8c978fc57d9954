#include "engine/rl/cartpole.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/error.h"

namespace pushtamp::rl {
namespace {

// one euler step of the published equations, written out independently
void ReferenceStep(double s[4], int action) {
  const double g = 9.8, mc = 1.0, mp = 0.1, l = 0.5, f = action == 1 ? 10.0 : -10.0, tau = 0.02;
  const double m = mc + mp;
  const double ct = std::cos(s[2]), st = std::sin(s[2]);
  const double tmp = (f + mp * l * s[3] * s[3] * st) / m;
  const double th_acc = (g * st - ct * tmp) / (l * (4.0 / 3.0 - mp * ct * ct / m));
  const double x_acc = tmp - mp * l * th_acc * ct / m;
  s[0] += tau * s[1];
  s[1] += tau * x_acc;
  s[2] += tau * s[3];
  s[3] += tau * th_acc;
}

TEST(CartPole, StepFollowsThePublishedEquations) {
  CartPole env;
  env.seed(3);
  double ref[4];
  for (int i = 0; i < 4; ++i) ref[i] = env.state()[i];
  const int actions[] = {1, 1, 0, 1, 0, 0, 0, 1};
  for (int a : actions) {
    const StepResult r = env.step(&a);
    ReferenceStep(ref, a);
    EXPECT_EQ(r.reward, 1.0F);
    for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(env.state()[i], ref[i]);
  }
  // pushing right accelerates the cart right and tips the pole left (theta_dot decreases)
  CartPole a, b;
  a.seed(1);
  b.seed(1);
  const int right = 1, left = 0;
  a.step(&right);
  b.step(&left);
  EXPECT_GT(a.state()[1], b.state()[1]);
  EXPECT_LT(a.state()[3], b.state()[3]);
}

TEST(CartPole, ResetIsSmallAndSeeded) {
  CartPole a, b;
  a.seed(42);
  b.seed(42);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(a.state()[i], b.state()[i]);
    EXPECT_LE(std::abs(a.state()[i]), 0.05);
  }
  b.seed(43);
  EXPECT_NE(a.state()[0], b.state()[0]);
}

TEST(CartPole, TerminatesWhenThePoleFalls) {
  CartPole env;
  env.seed(0);
  const int right = 1;
  int steps = 0;
  StepResult r;
  do {
    r = env.step(&right);
    ++steps;
  } while (!r.terminated && !r.truncated);
  // always pushing one way drops the pole within a few dozen steps (gym: ~9-10)
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.success);
  EXPECT_LT(steps, 60);
  EXPECT_GT(std::abs(env.state()[2]), 12.0 * 3.14159265358979 / 180.0 - 1e-12);
  EXPECT_THROW(env.step(&right), Error);
}

TEST(CartPole, TruncatesAtTheTimeLimit) {
  CartPoleParams p;
  p.max_steps = 5;
  CartPole env(p);
  env.seed(0);
  StepResult r;
  for (int i = 0; i < 5; ++i) {
    const int a = i % 2;
    r = env.step(&a);
    if (i < 4) {
      EXPECT_FALSE(r.truncated);
    }
  }
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
}

TEST(CartPole, SavedStateResumesExactly) {
  CartPole a;
  a.seed(9);
  const int one = 1;
  a.step(&one);
  const std::string saved = a.save_state();
  CartPole b;
  b.load_state(saved);
  for (int i = 0; i < 30; ++i) {
    const int act = (i * 7) % 2;
    const StepResult ra = a.step(&act), rb = b.step(&act);
    EXPECT_EQ(ra.terminated, rb.terminated);
    for (int k = 0; k < 4; ++k) ASSERT_EQ(a.state()[k], b.state()[k]);
    if (ra.terminated || ra.truncated) {
      a.reset();
      b.reset();
    }
  }
  EXPECT_THROW(b.load_state("garbage"), Error);
}

}  // namespace
}  // namespace pushtamp::rl
