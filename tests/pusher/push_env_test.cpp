#include "engine/pusher/push_env.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/pusher/pusher_fixture.h"

namespace pushtamp::pusher {
namespace {

namespace fs = std::filesystem;

// the separating push for Interlock2x2: from behind block_0 along +x, so the row block_0 /
// block_1 slides 6 cm past block_3 / block_2 and block_1 comes clear of block_2
constexpr int kSeparate[4] = {2, 12, 9, 12};
// through empty space near the grid's corner: moves nothing
constexpr int kEmpty[4] = {0, 0, 0, 5};

class PushEnvTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path dir = testing_support::ProcessTempDir("pushtamp_push_env_test_");
    PushEnvConfig c;
    c.datasets = {testing::WriteDataset(dir / "interlock.jsonl", {testing::Interlock2x2(), testing::Interlock2x2(0.4)}).string()};
    c.max_pushes = 3;
    shared_ = PushEnvShared::Load(c);
  }
  static void TearDownTestSuite() { shared_.reset(); }
  static std::shared_ptr<const PushEnvShared> shared_;
};
std::shared_ptr<const PushEnvShared> PushEnvTest::shared_;

TEST_F(PushEnvTest, ShapesAreThePapers) {
  PushEnv env(shared_);
  EXPECT_EQ(env.obs_spec().shape, (std::vector<int64_t>{1, 100, 100}));
  EXPECT_EQ(env.action_spec().nvec, (std::vector<int>{21, 31, 21, 31}));
}

TEST_F(PushEnvTest, TheInterlockIsUnsolvableBeforeAnyPush) {
  const tamp::Solver solver(*shared_->model, *shared_->files, shared_->tamp, shared_->motion);
  EXPECT_EQ(solver.solve(testing::Interlock2x2(), 1.0).status, tamp::Status::FAILED);
}

TEST_F(PushEnvTest, PushThroughEmptySpaceCostsTwoAndDoesNotAskTheSolver) {
  PushEnv env(shared_);
  env.reset_to(testing::Interlock2x2());
  const rl::StepResult r = env.step(kEmpty);
  EXPECT_FLOAT_EQ(r.reward, -2.0F);
  EXPECT_FALSE(r.terminated);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(env.last_outcome().solver_called);
  EXPECT_FALSE(env.last_outcome().push.valid_e);
  EXPECT_EQ(env.pushes(), 1);
}

TEST_F(PushEnvTest, PushIntoAWallCostsTwoAndPutsTheSceneBack) {
  PushEnv env(shared_);
  const scene::Scene s = testing::OneBlock(0.45, 0.0);
  env.reset_to(s);
  const int action[4] = {10, 15, 0, 15};  // the block 8 cm towards the x_min wall, 2 cm from it
  const rl::StepResult r = env.step(action);
  const PushOutcome& out = env.last_outcome();
  EXPECT_TRUE(out.push.valid_i) << out.push.reason_i;
  EXPECT_FALSE(out.push.valid_c);
  EXPECT_TRUE(out.push.scene_reset);
  EXPECT_FALSE(out.solver_called);
  EXPECT_FLOAT_EQ(r.reward, -2.0F);
  EXPECT_NEAR((env.scene().blocks[0].p_WB - s.blocks[0].p_WB).norm(), 0.0, 1e-9);
}

TEST_F(PushEnvTest, SeparatingPushEarnsTenAndEndsTheEpisode) {
  PushEnv env(shared_);
  env.reset_to(testing::Interlock2x2());
  const rl::StepResult r = env.step(kSeparate);
  const PushOutcome& out = env.last_outcome();
  ASSERT_TRUE(out.push.valid()) << out.push.reason_i << out.push.reason_e << out.push.reason_c;
  EXPECT_TRUE(out.solver_called);
  EXPECT_TRUE(out.solvable);
  EXPECT_FLOAT_EQ(r.reward, 10.0F);
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.success);
  EXPECT_FALSE(r.truncated);
}

// eq. 3's tolerance is counted solver work: a budget too small for the plan makes the same
// separating push earn 0, on any machine; neither run is the clock's
TEST_F(PushEnvTest, TheRewardsToleranceIsCountedWorkNotTheClock) {
  PushEnvConfig c = shared_->config;
  c.reward.tau_work = 1.0;
  PushEnv env(PushEnvShared::Load(c));
  env.reset_to(testing::Interlock2x2());
  const long long work_before = WorkCappedSolves(), wall_before = WallCappedSolves();
  const rl::StepResult r = env.step(kSeparate);
  const PushOutcome& out = env.last_outcome();
  ASSERT_TRUE(out.push.valid()) << out.push.reason_i << out.push.reason_e << out.push.reason_c;
  EXPECT_TRUE(out.solver_called);
  EXPECT_EQ(out.solve.status, StepStatus::TIMEOUT);
  EXPECT_TRUE(out.solve.stats.work_capped);
  EXPECT_FALSE(out.solve.stats.wall_capped);
  EXPECT_FALSE(out.solvable);
  EXPECT_FLOAT_EQ(r.reward, 0.0F);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(WorkCappedSolves() - work_before, 1);
  EXPECT_EQ(WallCappedSolves() - wall_before, 0);
  // the default budget leaves the push its +10, and the verdict was not capped at all
  PushEnv full(shared_);
  full.reset_to(testing::Interlock2x2());
  EXPECT_FLOAT_EQ(full.step(kSeparate).reward, 10.0F);
  EXPECT_FALSE(full.last_outcome().solve.stats.work_capped);
  EXPECT_FALSE(full.last_outcome().solve.stats.wall_capped);
}

TEST_F(PushEnvTest, MaxPushesTruncates) {
  PushEnv env(shared_);
  env.reset_to(testing::Interlock2x2());
  for (int i = 1; i <= 3; ++i) {
    const rl::StepResult r = env.step(kEmpty);
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, i == 3) << "push " << i;
  }
}

TEST_F(PushEnvTest, SameSeedAndActionsGiveTheSameTrajectory) {
  PushEnv a(shared_), b(shared_);
  a.seed(7);
  b.seed(7);
  const int actions[3][4] = {{10, 5, 10, 20}, {3, 12, 9, 12}, {kSeparate[0], kSeparate[1], kSeparate[2], kSeparate[3]}};
  std::vector<float> oa(10000), ob(10000);
  for (const auto& action : actions) {
    const rl::StepResult ra = a.step(action), rb = b.step(action);
    EXPECT_EQ(ra.reward, rb.reward);
    EXPECT_EQ(ra.terminated, rb.terminated);
    a.observe(oa.data());
    b.observe(ob.data());
    EXPECT_EQ(oa, ob);
    EXPECT_EQ(scene::ToJson(a.scene()).dump(), scene::ToJson(b.scene()).dump());
  }
}

TEST_F(PushEnvTest, SavedStateResumesTheSameEpisode) {
  PushEnv a(shared_), b(shared_);
  a.seed(11);
  a.step(kEmpty);
  b.seed(99);
  b.load_state(a.save_state());
  EXPECT_EQ(b.pushes(), 1);
  const rl::StepResult ra = a.step(kSeparate), rb = b.step(kSeparate);
  EXPECT_EQ(ra.reward, rb.reward);
  a.reset();
  b.reset();
  EXPECT_EQ(scene::ToJson(a.scene()).dump(), scene::ToJson(b.scene()).dump());
}

TEST_F(PushEnvTest, ActionOutsideTheGridIsAnError) {
  PushEnv env(shared_);
  const int bad[4] = {21, 0, 0, 0};
  EXPECT_THROW(env.step(bad), Error);
}

TEST(PushEnvConfig, UnknownFieldAndEmptyDatasetsAreErrors) {
  EXPECT_THROW(ParsePushEnvConfig({{"name", "push"}, {"datasets", {"a.jsonl"}}, {"tau", 1}}, "c.json"), Error);
  EXPECT_THROW(ParsePushEnvConfig({{"name", "push"}, {"datasets", nlohmann::json::array()}}, "c.json"), Error);
  EXPECT_THROW(ParsePushEnvConfig({{"name", "push"}, {"datasets", {"a.jsonl"}}, {"max_pushes", 0}}, "c.json"), Error);
  const PushEnvConfig c = ParsePushEnvConfig({{"name", "push"}, {"datasets", {"d/a.jsonl"}}, {"tau_s", 0.5}, {"tau_work", 1234.0}}, "cfg/c.json");
  EXPECT_EQ(c.datasets, std::vector<std::string>{"cfg/d/a.jsonl"});
  EXPECT_DOUBLE_EQ(c.reward.tau_s, 0.5);
  EXPECT_DOUBLE_EQ(c.reward.tau_work, 1234.0);
}

TEST(PushEnvConfig, DatasetOfOnlySolvableScenesIsReportedOnReset) {
  const fs::path dir = testing_support::ProcessTempDir("pushtamp_push_env_test_");
  PushEnvConfig c;
  c.datasets = {testing::WriteDataset(dir / "solvable.jsonl", {testing::OneBlock(0.5, 0.0)}).string()};
  PushEnv env(PushEnvShared::Load(c));
  EXPECT_THROW(env.seed(1), Error);
  EXPECT_GT(env.skipped_starts(), 0);
}

TEST(PushEnvConfig, AGeneratorInsteadOfDatasets) {
  const PushEnvConfig c = ParsePushEnvConfig({{"name", "push"}, {"generator", "cluster"}, {"blocks", 6}}, "c.json");
  EXPECT_EQ(c.generator, "cluster");
  EXPECT_EQ(c.blocks, 6);
  EXPECT_TRUE(c.datasets.empty());
  auto error = [](const nlohmann::json& j) {
    return testing_support::ErrorOf([&] { ParsePushEnvConfig(j, "c.json"); });
  };
  EXPECT_NE(error({{"name", "push"}, {"generator", "spiral"}}).find("c.json: field 'env.generator'"), std::string::npos);
  EXPECT_NE(error({{"name", "push"}, {"generator", "uniform"}, {"datasets", {"a.jsonl"}}}).find("not both"),
            std::string::npos);
  EXPECT_NE(error({{"name", "push"}, {"datasets", {"a.jsonl"}}, {"blocks", 5}}).find("env.blocks"), std::string::npos);
  EXPECT_NE(error({{"name", "push"}, {"generator", "uniform"}, {"blocks", 0}}).find("env.blocks"), std::string::npos);
  EXPECT_NE(error({{"name", "push"}}).find("env.datasets"), std::string::npos);
}

TEST(PushEnvConfig, GeneratedStartsAreUnsolvableAndFollowTheSeed) {
  PushEnvConfig c;
  c.generator = "interlock";
  c.blocks = 5;
  const auto shared = PushEnvShared::Load(c);
  EXPECT_TRUE(shared->scenes.empty());
  PushEnv a(shared), b(shared);
  a.seed(7);
  b.seed(7);
  EXPECT_GE(a.generated_seed(), 0);
  EXPECT_EQ(a.generated_seed(), b.generated_seed());
  EXPECT_EQ(a.start(), nullptr);
  EXPECT_EQ(scene::ToJson(a.scene()).dump(), scene::ToJson(b.scene()).dump());
  // the start is the generator's scene of that seed, which the solver cannot solve
  const scene::Scene start = scene::Generate("interlock", 5, static_cast<uint64_t>(a.generated_seed()),
                                             scene::DefaultGeneratorConfig());
  EXPECT_EQ(scene::ToJson(a.scene()).dump(), scene::ToJson(start).dump());
  EXPECT_FALSE(a.oracle().Solve(start).solved());
  // another seed, another start; the state carries the generated seed
  b.seed(8);
  EXPECT_NE(a.generated_seed(), b.generated_seed());
  b.load_state(a.save_state());
  EXPECT_EQ(b.generated_seed(), a.generated_seed());
  EXPECT_EQ(scene::ToJson(b.scene()).dump(), scene::ToJson(a.scene()).dump());
}

// a generator that cannot place its cubes for a drawn seed makes no start: the draw is counted and
// another is drawn (training once died on a cluster seed that gave up after 200 attempts)
TEST(PushEnvConfig, AStartTheGeneratorCannotMakeIsDrawnAgainAndCounted) {
  const fs::path dir = testing_support::ProcessTempDir("pushtamp_push_env_test_");
  StartSource interlocks;
  interlocks.datasets = {testing::WriteDataset(dir / "interlock.jsonl", {testing::Interlock2x2()}).string()};
  StartSource cramped;  // 8 cubes in a 6 cm square: no seed places them
  cramped.generator = "uniform";
  cramped.blocks = {8};
  cramped.region_m = 0.06;
  PushEnvConfig c;
  c.starts = {interlocks, cramped};
  PushEnv env(PushEnvShared::Load(c));
  for (int i = 0; i < 10; ++i) env.reset();
  EXPECT_GT(env.unplaceable_starts(), 0);
  EXPECT_EQ(env.start_source(), 0);
  // the count survives a saved state
  PushEnv other(PushEnvShared::Load(c));
  other.load_state(env.save_state());
  EXPECT_EQ(other.unplaceable_starts(), env.unplaceable_starts());
  // a source that never makes a scene is named, not reported as solvable
  c.starts = {cramped};
  PushEnv only(PushEnvShared::Load(c));
  const std::string error = testing_support::ErrorOf([&] { only.seed(1); });
  EXPECT_NE(error.find("could not be made"), std::string::npos) << error;
  EXPECT_NE(error.find("uniform generator"), std::string::npos) << error;
}

}  // namespace
}  // namespace pushtamp::pusher
