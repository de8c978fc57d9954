#pragma once

#include <chrono>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "engine/common/step_status.h"
#include "engine/rl/checkpoint_state.h"
#include "engine/rl/config.h"
#include "engine/rl/ppo.h"
#include "engine/rl/policy.h"
#include "engine/rl/rollout.h"
#include "engine/rl/vec_env.h"

namespace pushtamp::distributed {
class Group;
}

namespace pushtamp::rl {

using Status = StepStatus;

// what one update did; one row of metrics.csv
struct UpdateMetrics {
  int64_t update = 0;        // 1-based
  int64_t global_step = 0;   // environment steps so far (all environments)
  int episodes = 0;          // finished in this update
  int window_episodes = 0;   // in the running window (<= solve.window)
  double mean_return = 0.0;  // over the window
  double mean_length = 0.0;
  double success_rate = 0.0;
  UpdateStats ppo;
  double steps_per_s = 0.0;  // environment steps / wall time, this update (rollout + update)
  double wall_s = 0.0;       // since initialize() (this process)
};

struct EvalResult {
  int episodes = 0;
  double mean_return = 0.0;
  double mean_length = 0.0;
  double success_rate = 0.0;
};

// ppo training as a stepping algorithm: initialize(), then step() runs one update (collect a
// rollout of num_steps x num_envs, compute gae, run the ppo epochs) and says whether the run
// is solved, still going, or out of steps. torch-free header; the nets live behind Policy.
//
// over an mpi group of n ranks (docs/rl.md, "over mpi") every rank collects its own rollout of
// num_steps x num_envs with its own environments and generator; rank 0, the learner, runs one
// ppo update on all ranks' transitions joined and broadcasts the parameters. initialize(),
// step() and load_checkpoint() are then collective (evaluate() stays each rank's own); only rank 0 holds the window and
// the checkpoint (which carries every rank's generator and environments).
class Trainer {
 public:
  // group: the ranks to train over (null or a group of one: this process alone)
  explicit Trainer(TrainConfig config, const distributed::Group* group = nullptr);
  ~Trainer();

  void initialize();
  Status step();
  // step() until not IN_PROGRESS; on_update is called after every update
  Status train(const std::function<void(const UpdateMetrics&)>& on_update = {});

  // exact resume: weights, adam state, generators, environments, counters, episode window.
  // over mpi: save_checkpoint writes on rank 0 only (a no-op elsewhere); load_checkpoint is
  // collective (rank 0 reads the file and sends each rank its part)
  void save_checkpoint(const std::filesystem::path& path) const;
  void load_checkpoint(const std::filesystem::path& path);
  void export_policy(const std::filesystem::path& path) const { ExportPolicyWeights(*policy_, path); }

  // run fresh environments (seeded apart from training) until `episodes` finish
  EvalResult evaluate(int episodes, bool greedy, uint64_t seed) const;

  const TrainConfig& config() const { return config_; }
  const Policy& policy() const { return *policy_; }
  Policy& policy() { return *policy_; }
  const std::vector<UpdateMetrics>& history() const { return history_; }
  // environment steps so far, every rank's
  int64_t global_step() const { return global_step_; }
  // updates in the whole run: total_steps over the transitions of one update (every rank's)
  int64_t num_updates() const;
  int64_t steps_per_update() const;
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  int64_t updates_done() const { return update_; }
  bool solved() const { return solved_step_ >= 0; }
  int64_t solved_at_step() const { return solved_step_; }  // -1 when not (yet) solved
  // what must match between a checkpoint and the trainer loading it
  std::string fingerprint() const;

 private:
  void collect_rollout();
  void add_episodes(const std::vector<EpisodeInfo>& episodes);
  // the ppo update: on the own rollout, or (mpi) on every rank's, run by rank 0
  UpdateStats update();
  // rank 0's parameters on every rank (mpi)
  void broadcast_parameters();
  // throws on every rank when `error` is not empty on some rank (mpi: one rank's failure, not a hang)
  void agree(const std::string& error, const char* what) const;
  RankState own_state() const;

  TrainConfig config_;
  const distributed::Group* group_ = nullptr;
  int rank_ = 0, ranks_ = 1;
  std::vector<RankState> rank_states_;      // rank 0 over mpi: ranks 1..'s, after their last rollout
  std::vector<EpisodeInfo> rollout_episodes_;  // finished in this rollout (sent to rank 0)
  std::unique_ptr<VecEnv> envs_;
  std::unique_ptr<Policy> policy_;
  std::unique_ptr<PpoUpdater> updater_;
  RolloutBuffer buffer_;
  std::mt19937_64 rng_;
  std::deque<EpisodeInfo> window_;
  std::vector<UpdateMetrics> history_;
  std::vector<int> actions_;
  int64_t update_ = 0;
  int64_t global_step_ = 0;
  int64_t solved_step_ = -1;
  int finished_this_update_ = 0;
  bool initialized_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace pushtamp::rl
