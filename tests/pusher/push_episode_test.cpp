#include "engine/pusher/push_episode.h"

#include <memory>
#include <thread>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/pusher/push_env.h"
#include "engine/render/egl_context.h"
#include "engine/render/gl.h"
#include "tests/pusher/pusher_fixture.h"

namespace pushtamp::pusher {
namespace {

// proposes a fixed list of pushes in turn, and records what it was told to avoid
class ScriptedPusher : public Pusher {
 public:
  explicit ScriptedPusher(std::vector<push::PushAction> script) : script_(std::move(script)) {}
  std::string name() const override { return "scripted"; }
  std::vector<PushProposal> Propose(const cv::Mat&, int) override { return {}; }
  push::PushAction Choose(const cv::Mat&, std::mt19937_64&, const std::vector<push::PushAction>& avoid) override {
    avoided.push_back(avoid.size());
    return script_[std::min(next_++, script_.size() - 1)];
  }
  std::vector<size_t> avoided;

 private:
  std::vector<push::PushAction> script_;
  size_t next_ = 0;
};

struct EpisodeWorld {
  EpisodeWorld() {
    PushEnvConfig c;
    c.datasets = {testing::WriteDataset(testing_support::ProcessTempDir("pushtamp_episode_test_") / "d.jsonl",
                                        {testing::Interlock2x2()})
                      .string()};
    shared = PushEnvShared::Load(c);
    solver = std::make_unique<tamp::Solver>(*shared->model, *shared->files, shared->tamp, shared->motion);
    oracle = std::make_unique<PushOracle>(shared->model, shared->push, shared->motion, shared->observation, *solver,
                                          RewardConfig{});
  }
  std::shared_ptr<const PushEnvShared> shared;
  std::unique_ptr<tamp::Solver> solver;
  std::unique_ptr<PushOracle> oracle;
};

// an oracle made on a worker (as the studio makes its worlds) and destroyed on a thread where
// another context is current (the studio's ui thread) leaves that context current
TEST(PushOracle, DestroyedWhereAnotherContextIsCurrentLeavesThatContextCurrent) {
  const std::unique_ptr<render::EglContext> mine = render::EglContext::Create();
  mine->MakeCurrent();
  std::unique_ptr<EpisodeWorld> s;
  std::thread([&] { s = std::make_unique<EpisodeWorld>(); }).join();
  ASSERT_TRUE(render::HaveCurrentGlContext());
  s.reset();
  EXPECT_TRUE(render::HaveCurrentGlContext());
  mine->ReleaseCurrent();
}

TEST(PushEpisode, SolvableSceneIsSolvedWithoutAPush) {
  EpisodeWorld s;
  ScriptedPusher pusher({{0, 0, 0, 5}});
  PushEpisode episode(*s.oracle, pusher, 10, 1);
  EXPECT_EQ(episode.initialize(testing::OneBlock(0.5, 0.0)), StepStatus::SOLVED);
  EXPECT_TRUE(episode.solvable_at_start());
  EXPECT_EQ(episode.step(), StepStatus::SOLVED);
  EXPECT_TRUE(episode.pushes().empty());
  EXPECT_TRUE(pusher.avoided.empty());
}

TEST(PushEpisode, SeparatingPushSolvesAndKeepsThePlan) {
  EpisodeWorld s;
  ScriptedPusher pusher({{0, 0, 0, 5}, {2, 12, 9, 12}});
  PushEpisode episode(*s.oracle, pusher, 10, 1);
  ASSERT_EQ(episode.initialize(testing::Interlock2x2()), StepStatus::IN_PROGRESS);
  EXPECT_EQ(episode.step(), StepStatus::IN_PROGRESS);  // the empty push: invalid
  EXPECT_FALSE(episode.pushes()[0].valid);
  EXPECT_FALSE(episode.pushes()[0].reason.empty());
  EXPECT_EQ(episode.step(), StepStatus::SOLVED);
  ASSERT_EQ(episode.pushes().size(), 2u);
  EXPECT_TRUE(episode.pushes()[1].valid);
  EXPECT_EQ(episode.invalid_pushes(), 1);
  EXPECT_FLOAT_EQ(episode.episode_return(), 8.0F);
  EXPECT_TRUE(episode.last_solve().solved());
  EXPECT_EQ(episode.last_solve().steps.size(), 8u);  // a pick and a place per block
  // the second choice was told to avoid the first push (it was invalid)
  EXPECT_EQ(pusher.avoided, (std::vector<size_t>{0, 1}));
}

// a run avoids every push it has made, valid or not: a valid push that left the scene unsolvable
// barely changes the image when the cube hardly moved, and a greedy policy would repeat it
TEST(TriedPushes, EveryPushOfTheRunIsAvoidedValidOrNot) {
  TriedPushes tried;
  tried.Record({0, 0, 0, 5}, false);
  tried.Record({2, 12, 9, 12}, true);
  tried.Record({3, 4, 5, 6}, false);
  EXPECT_EQ(tried.avoid(), (std::vector<push::PushAction>{{0, 0, 0, 5}, {2, 12, 9, 12}, {3, 4, 5, 6}}));
  tried.Clear();
  EXPECT_TRUE(tried.avoid().empty());
}

TEST(PushEpisode, MaxPushesWithoutSuccessFails) {
  EpisodeWorld s;
  ScriptedPusher pusher({{0, 0, 0, 5}});
  PushEpisode episode(*s.oracle, pusher, 3, 1);
  episode.initialize(testing::Interlock2x2());
  EXPECT_EQ(episode.run(), StepStatus::FAILED);
  EXPECT_EQ(episode.pushes().size(), 3u);
  EXPECT_EQ(episode.invalid_pushes(), 3);
}

TEST(PushEpisode, StepBeforeInitializeIsAnError) {
  EpisodeWorld s;
  ScriptedPusher pusher({{0, 0, 0, 5}});
  PushEpisode episode(*s.oracle, pusher, 3, 1);
  EXPECT_THROW(episode.step(), Error);
}

}  // namespace
}  // namespace pushtamp::pusher
