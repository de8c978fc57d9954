// what mpi ranks send the learner: a rollout packed and unpacked whole, joined in rank order
#include "engine/rl/rollout_exchange.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"

namespace pushtamp::rl {
namespace {

// a 3-step, 2-env rollout whose every value says where it is: rank * 1000 + transition
RolloutBuffer Numbered(int rank) {
  RolloutBuffer b(3, 2, 2, 1, 3);
  for (int i = 0; i < b.size(); ++i) {
    const float v = static_cast<float>(rank * 1000 + i);
    b.obs[static_cast<size_t>(2 * i)] = v;
    b.obs[static_cast<size_t>(2 * i + 1)] = -v;
    b.actions[static_cast<size_t>(i)] = rank * 1000 + i;
    b.masks[static_cast<size_t>(3 * i + 1)] = static_cast<uint8_t>(i % 2);
    b.logprobs[static_cast<size_t>(i)] = v + 0.25F;
    b.values[static_cast<size_t>(i)] = v + 0.5F;
    b.rewards[static_cast<size_t>(i)] = v + 0.75F;
    b.dones[static_cast<size_t>(i)] = static_cast<uint8_t>(i == 3);
    b.advantages[static_cast<size_t>(i)] = v - 0.25F;
    b.returns[static_cast<size_t>(i)] = v - 0.5F;
  }
  return b;
}

TEST(RolloutExchange, APackedRolloutUnpacksWhole) {
  const RolloutBuffer b = Numbered(1);
  const std::vector<EpisodeInfo> episodes = {{2.5F, 7, true, 1}, {-4.0F, 3, false, 0}};
  const std::string packed = PackRankRollout(b, episodes, "{\"rng\": \"x\"}");
  const RankRollout r = UnpackRankRollout(packed);
  EXPECT_EQ(r.buffer.num_steps, 3);
  EXPECT_EQ(r.buffer.num_envs, 2);
  EXPECT_EQ(r.buffer.obs, b.obs);
  EXPECT_EQ(r.buffer.actions, b.actions);
  EXPECT_EQ(r.buffer.masks, b.masks);
  EXPECT_EQ(r.buffer.logprobs, b.logprobs);
  EXPECT_EQ(r.buffer.values, b.values);
  EXPECT_EQ(r.buffer.rewards, b.rewards);
  EXPECT_EQ(r.buffer.dones, b.dones);
  EXPECT_EQ(r.buffer.advantages, b.advantages);
  EXPECT_EQ(r.buffer.returns, b.returns);
  ASSERT_EQ(r.episodes.size(), 2u);
  EXPECT_EQ(r.episodes[0].episode_return, 2.5F);
  EXPECT_EQ(r.episodes[0].length, 7);
  EXPECT_TRUE(r.episodes[0].success);
  EXPECT_EQ(r.episodes[1].env, 0);
  EXPECT_EQ(r.state, "{\"rng\": \"x\"}");
  // cut short, or not a rollout: an error, not a crash
  EXPECT_THROW(UnpackRankRollout(packed.substr(0, packed.size() - 3)), Error);
  EXPECT_THROW(UnpackRankRollout(packed + "x"), Error);
  EXPECT_THROW(UnpackRankRollout("not a rollout at all"), Error);
}

TEST(RolloutExchange, JoinedRolloutsAreOneVectorOfEveryRanksEnvironments) {
  const RolloutBuffer a = Numbered(0), b = Numbered(1);
  const RolloutBuffer j = JoinRollouts({&a, &b});
  EXPECT_EQ(j.num_steps, 3);
  EXPECT_EQ(j.num_envs, 4);
  // step t: rank 0's two environments, then rank 1's
  for (int t = 0; t < 3; ++t) {
    for (int r = 0; r < 2; ++r) {
      for (int e = 0; e < 2; ++e) {
        const size_t at = static_cast<size_t>(t * 4 + r * 2 + e);
        const int from = t * 2 + e;
        EXPECT_EQ(j.actions[at], r * 1000 + from);
        EXPECT_EQ(j.obs[2 * at + 1], -static_cast<float>(r * 1000 + from));
        EXPECT_EQ(j.advantages[at], static_cast<float>(r * 1000 + from) - 0.25F);
        EXPECT_EQ(j.masks[3 * at + 1], static_cast<uint8_t>(from % 2));
      }
    }
  }
  RolloutBuffer other(2, 2, 2, 1, 3);
  EXPECT_THROW(JoinRollouts({&a, &other}), Error);
  EXPECT_EQ(UnpackFloats(PackFloats({1.5F, -2.0F})), (std::vector<float>{1.5F, -2.0F}));
}

}  // namespace
}  // namespace pushtamp::rl
