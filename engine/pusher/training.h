#pragma once

// the pusher's training run (pushtamp train-pusher): ppo from engine/rl on PushEnv, with
// metrics.csv, curves.png, an atomic checkpoint after every update (exact resume) and policy.pt
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pushtamp::pusher {

struct TrainingOptions {
  std::filesystem::path config;  // "" = assets/config/pusher.json
  std::filesystem::path out_dir;
  std::optional<int64_t> steps;  // overrides ppo.total_steps
  std::optional<uint64_t> seed;
  std::optional<int> env_threads;  // overrides env_threads (e.g. 1 per rank with as many ranks as cores)
  bool resume = false;           // continue from out_dir/checkpoint.pt when it exists
  // > 0: the policy is also exported as out_dir/snapshots/policy-<step>.pt after the update that
  // reaches each multiple of this many steps (for the learned result against training steps)
  int64_t snapshot_every_steps = 0;
  bool progress = true;
  std::ostream* progress_out = nullptr;
  // stop after this many updates in this process (tests: a run cut short, as by a kill)
  std::optional<int64_t> stop_after_updates;
};

// runs (or resumes) the training; returns the summary printed by --json. throws pushtamp::Error
// for a bad config, a checkpoint of another run, or unwritable outputs
nlohmann::json TrainPusher(const TrainingOptions& options);

// the three learning curves of paper fig. 7 from a metrics.csv: mean episode return, invalid
// pushes per episode, and the made-solvable rate, against environment steps
void PlotPusherCurves(const std::filesystem::path& metrics_csv, const std::filesystem::path& png,
                      double invalid_reward, double solved_reward, const std::string& title);

// the same three curves for several runs in one plot (one colour per run, its label in the legend):
// the training seeds of one recipe side by side (scripts/make_pusher_model --seeds). throws
// pushtamp::Error naming a file that is missing or lacks a column, or for more than 6 runs
struct LabelledMetrics {
  std::string label;
  std::filesystem::path metrics_csv;
};
void PlotPusherRuns(const std::vector<LabelledMetrics>& runs, const std::filesystem::path& png, double invalid_reward,
                    double solved_reward, const std::string& title);

}  // namespace pushtamp::pusher
