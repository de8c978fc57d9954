#include "engine/pusher/heuristic_pusher.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/pusher/push_env.h"
#include "engine/pusher/random_pusher.h"
#include "tests/pusher/pusher_fixture.h"

namespace pushtamp::pusher {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const PushEnvShared> Shared() {
  static std::shared_ptr<const PushEnvShared> shared = [] {
    PushEnvConfig c;
    c.datasets = {testing::WriteDataset(testing_support::ProcessTempDir("pushtamp_heuristic_test_") / "d.jsonl",
                                        {testing::Interlock2x2()})
                      .string()};
    return PushEnvShared::Load(c);
  }();
  return shared;
}

TEST(HeuristicPusher, EmptyBinHasNothingToPush) {
  HeuristicPusher h(PusherGeometry::Default());
  EXPECT_TRUE(h.Propose(cv::Mat(100, 100, CV_8U, cv::Scalar(0)), 5).empty());
}

TEST(HeuristicPusher, ProposalsAreDistinctRankedAndInsideTheGrid) {
  PushEnv env(Shared());
  env.reset_to(testing::Interlock2x2(0.3));
  std::vector<float> obs(10000);
  env.observe(obs.data());
  cv::Mat objects(100, 100, CV_8U);
  for (int i = 0; i < 10000; ++i) objects.data[i] = obs[static_cast<size_t>(i)] > 0.5F ? 1 : 0;
  HeuristicPusher h(PusherGeometry::Default());
  const std::vector<PushProposal> top = h.Propose(objects, 8);
  ASSERT_EQ(top.size(), 8u);
  // the probabilities are the softmax (gain 4) of the scores over the list, computed here
  double norm = 0;
  for (const PushProposal& p : top) norm += std::exp(4.0 * (p.score - top.front().score));
  // scores that differ (a uniform list would then be off by ~1e-4, the tolerance is 1e-12)
  EXPECT_GT(top.front().score - top.back().score, 1e-4);
  for (size_t i = 0; i < top.size(); ++i) {
    const push::PushAction& a = top[i].action;
    EXPECT_TRUE(a.sx >= 0 && a.sx < 21 && a.ex >= 0 && a.ex < 21 && a.sy >= 0 && a.sy < 31 && a.ey >= 0 && a.ey < 31);
    if (i > 0) {
      EXPECT_GE(top[i - 1].score, top[i].score);
    }
    for (size_t j = 0; j < i; ++j) EXPECT_FALSE(top[i].action == top[j].action);
    EXPECT_FALSE(top[i].why.empty());
    EXPECT_NEAR(top[i].probability, std::exp(4.0 * (top[i].score - top.front().score)) / norm, 1e-12) << i;
  }
}

// the heuristic's best push on a jammed 2 x 2 is a valid push (it moves blocks, hits no wall)
TEST(HeuristicPusher, BestPushOnAnInterlockIsValid) {
  for (double yaw : {0.0, 0.3, -0.6}) {
    PushEnv env(Shared());
    env.reset_to(testing::Interlock2x2(yaw));
    std::vector<float> obs(10000);
    env.observe(obs.data());
    cv::Mat objects(100, 100, CV_8U);
    for (int i = 0; i < 10000; ++i) objects.data[i] = obs[static_cast<size_t>(i)] > 0.5F ? 1 : 0;
    HeuristicPusher h(PusherGeometry::Default());
    std::mt19937_64 rng(1);
    const push::PushAction a = h.Choose(objects, rng);
    const int action[4] = {a.sx, a.sy, a.ex, a.ey};
    env.step(action);
    const PushOutcome& out = env.last_outcome();
    EXPECT_TRUE(out.push.valid()) << "yaw " << yaw << ": " << out.push.reason_i << out.push.reason_e << out.push.reason_c;
  }
}

TEST(RandomPusher, SameSeedSameChoicesAndAvoidedPushesAreNotChosen) {
  RandomPusher p(push::PushGrid{});
  const cv::Mat none(100, 100, CV_8U, cv::Scalar(0));
  std::mt19937_64 a(4), b(4);
  const push::PushAction first = p.Choose(none, a);
  EXPECT_EQ(first, p.Choose(none, b));
  std::mt19937_64 c(4);
  EXPECT_FALSE(p.Choose(none, c, {first}) == first);
}

}  // namespace
}  // namespace pushtamp::pusher
