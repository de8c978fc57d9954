// end-to-end: ppo must solve the reference tasks. one seed each (the 3-seed cartpole run is
// scripts/rl_reference.sh); the thresholds are the issue's, not relaxed.
#include <gtest/gtest.h>

#include "engine/rl/selftest.h"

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

}  // namespace
}  // namespace pushtamp::rl
