// pushtamp train-pusher: ppo on the push env, the solver's verdict as reward (paper sec. iii-d)
#include <cstdio>
#include <iostream>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/distributed/group.h"
#include "engine/pusher/training.h"

namespace pushtamp::app {

namespace {

struct TrainArgs {
  std::string config, out;
  long long steps = 0;
  long long seed = -1;
  long long snapshot_every = 0;
  int env_threads = 0;
  bool resume = false, json = false, no_progress = false;
};

void Run(const TrainArgs& a) {
  pusher::TrainingOptions o;
  o.config = a.config;
  o.out_dir = a.out;
  if (a.steps > 0) o.steps = a.steps;
  if (a.seed >= 0) o.seed = static_cast<uint64_t>(a.seed);
  if (a.env_threads > 0) o.env_threads = a.env_threads;
  o.resume = a.resume;
  o.snapshot_every_steps = a.snapshot_every;
  o.progress = !a.no_progress;
  o.progress_out = &std::cerr;
  const nlohmann::json r = pusher::TrainPusher(o);
  // under mpirun rank 0 speaks for the run
  if (!distributed::Group::World().is_root()) return;
  PrintResult(a.json, r, [&] {
    std::printf("trained %lld of %lld steps (%lld updates, %d rank(s)) in %.1f s, %.1f steps/s%s\n",
                r["steps_trained"].get<long long>(), r["total_steps"].get<long long>(), r["updates"].get<long long>(),
                r["ranks"].get<int>(), r["wall_s"].get<double>(), r["steps_per_s"].get<double>(),
                r["resumed_from_step"].get<long long>() > 0 ? " (resumed)" : "");
    std::printf("last %d episodes: mean return %.2f, made solvable %.1f %%, %.2f invalid pushes per episode, %.2f pushes\n",
                r["window_episodes"].get<int>(), r["window_mean_return"].get<double>(),
                100 * r["window_made_solvable"].get<double>(), r["window_invalid_pushes_per_episode"].get<double>(),
                r["window_mean_pushes"].get<double>());
    for (const auto& [name, path] : r["files"].items()) std::printf("  %-10s %s\n", name.c_str(), path.get<std::string>().c_str());
  });
  const long long capped = r["wall_capped_solves"].get<long long>();
  if (capped > 0) {
    std::fprintf(stderr, "train-pusher: WARNING: %lld solve(s) hit the wall-clock cap (env.tau_s): their rewards depend "
                 "on this machine's load, so this run is not reproducible; raise env.tau_s\n", capped);
  }
  const long long transits = r["wall_capped_transits"].get<long long>();
  if (transits > 0) {
    std::fprintf(stderr, "train-pusher: WARNING: %lld push transit(s) hit the wall-clock safety cap (push.json "
                 "transit_wall_cap_s): their rewards depend on this machine's load\n", transits);
  }
}

}  // namespace

void RegisterTrainPusherCommand(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand("train-pusher", "train the pusher with ppo on the solver's reward (under mpirun: "
                                                     "rollouts on every rank, one update on rank 0)");
  cmd->add_option("--config", args->config, "training config (default assets/config/pusher.json)");
  cmd->add_option("--out", args->out, "output folder: metrics.csv, curves.png, checkpoint.pt, policy.pt")->required();
  cmd->add_option("--steps", args->steps, "environment steps in all (overrides ppo.total_steps)")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "seed (overrides the config's)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--env-threads", args->env_threads, "environment threads of each process (overrides env_threads; "
                  "under mpirun: per rank)")->check(CLI::PositiveNumber);
  cmd->add_option("--snapshot-every", args->snapshot_every, "also export OUT/snapshots/policy-STEP.pt every this many steps")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--resume", args->resume, "continue from OUT/checkpoint.pt when it exists (exactly where it stopped)");
  cmd->add_flag("--no-progress", args->no_progress, "no progress bar");
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
