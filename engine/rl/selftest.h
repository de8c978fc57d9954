#pragma once

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/rl/config.h"
#include "engine/rl/trainer.h"

namespace pushtamp::rl {

struct SelftestOptions {
  std::string env = "cartpole";           // cartpole | gridpush
  std::filesystem::path config;           // empty: assets/config/rl/<env>_ppo.json
  std::optional<uint64_t> seed;           // overrides the config's seed
  std::optional<int64_t> steps;           // overrides ppo.total_steps
  std::filesystem::path out_dir;          // empty: nothing written
  std::filesystem::path resume;           // a checkpoint to resume from
  int eval_episodes = 100;                // greedy evaluation after training
  bool progress = false;                  // progress bar on `progress_out`
  std::ostream* progress_out = nullptr;
};

// train ppo on a reference task and judge it against the config's solve criterion. writes
// metrics.csv, learning_curve.png, checkpoint.pt (every update, atomically) and policy.pt
// (exported weights) into out_dir. the result json has "passed" and every number measured.
nlohmann::json RunSelftest(const SelftestOptions& options);

// the default config path for an environment name
std::filesystem::path DefaultConfigPath(const std::string& env);

}  // namespace pushtamp::rl
