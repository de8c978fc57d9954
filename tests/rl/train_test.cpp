// end-to-end: ppo must solve the reference tasks. one seed each (the 3-seed cartpole run is
// scripts/rl_reference.sh); the thresholds are the issue's, not relaxed.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/rl/selftest.h"
#include "tests/support/test_support.h"

namespace pushtamp::rl {
namespace {

TEST(Train, CartPoleReaches475OverTheLast100EpisodesWithin200kSteps) {
  SelftestOptions o;
  o.env = "cartpole";
  o.seed = 1;
  const nlohmann::json r = RunSelftest(o);
  EXPECT_EQ(r["total_steps"], 200000);
  EXPECT_TRUE(r["solved"].get<bool>()) << r.dump(2);
  EXPECT_GE(r["final_window_mean_return"].get<double>(), 475.0) << r.dump(2);
  EXPECT_LE(r["solved_at_step"].get<int64_t>(), 200000);
  // the greedy policy, on fresh episodes
  EXPECT_GE(r["eval_greedy"]["mean_return"].get<double>(), 475.0) << r.dump(2);
}

TEST(Train, GridPushCnnReaches95PercentSuccess) {
  SelftestOptions o;
  o.env = "gridpush";
  o.seed = 1;
  const nlohmann::json r = RunSelftest(o);
  EXPECT_TRUE(r["solved"].get<bool>()) << r.dump(2);
  EXPECT_GE(r["final_window_success_rate"].get<double>(), 0.95) << r.dump(2);
  EXPECT_GE(r["eval_greedy"]["success_rate"].get<double>(), 0.95) << r.dump(2);
}

int CountLines(const std::filesystem::path& p) {
  std::ifstream in(p);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(Selftest, WritesItsFilesAndResumesFromTheCheckpoint) {
  namespace fs = std::filesystem;
  const fs::path dir = ::pushtamp::testing_support::TestTempDir() / "pushtamp_rl_selftest_resume";
  fs::remove_all(dir);
  SelftestOptions o;
  o.env = "cartpole";
  o.steps = 512;  // two updates of 8 x 32
  o.out_dir = dir;
  o.eval_episodes = 8;
  nlohmann::json r = RunSelftest(o);
  EXPECT_FALSE(r["passed"].get<bool>());
  EXPECT_EQ(r["updates"], 2);
  for (const char* f : {"metrics.csv", "learning_curve.png", "checkpoint.pt", "policy.pt"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  EXPECT_FALSE(fs::exists(dir / "checkpoint.pt.tmp"));
  EXPECT_EQ(CountLines(dir / "metrics.csv"), 3);
  o.resume = dir / "checkpoint.pt";
  o.steps = 1024;
  r = RunSelftest(o);
  EXPECT_EQ(r["updates"], 4);
  EXPECT_EQ(r["steps_trained"], 1024);
  EXPECT_EQ(CountLines(dir / "metrics.csv"), 5);  // appended
  // a gridpush run refuses the cartpole checkpoint
  o.env = "gridpush";
  EXPECT_THROW(RunSelftest(o), Error);
  o.env = "pong";
  EXPECT_THROW(RunSelftest(o), Error);
}

}  // namespace
}  // namespace pushtamp::rl
