// pushtamp train-pusher: ppo on the push env, the solver's verdict as reward (paper sec. iii-d)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/assets.h"
#include "engine/common/error.h"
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

struct PlotArgs {
  std::vector<std::string> runs;  // LABEL=metrics.csv or metrics.csv
  std::string config, out, title = "pusher training";
};

void RunPlot(const PlotArgs& a) {
  // the rewards that turn a window's return into its invalid pushes: the training config's
  const std::filesystem::path config = a.config.empty() ? AssetPath("config/pusher.json") : std::filesystem::path(a.config);
  std::ifstream in(config);
  if (!in) throw FileError(config.string(), "cannot read the training config");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw FileError(config.string(), std::string("not json: ") + e.what());
  }
  const nlohmann::json env = j.value("env", nlohmann::json::object());
  std::vector<pusher::LabelledMetrics> runs;
  for (const std::string& r : a.runs) {
    const size_t eq = r.find('=');
    runs.push_back(eq == std::string::npos ? pusher::LabelledMetrics{"", r}
                                           : pusher::LabelledMetrics{r.substr(0, eq), r.substr(eq + 1)});
  }
  pusher::PlotPusherRuns(runs, a.out, env.value("invalid_reward", -2.0), env.value("solved_reward", 10.0), a.title);
  std::printf("%s\n", a.out.c_str());
}

}  // namespace

void RegisterTrainPusherCommand(CLI::App& app) {
  auto plot_args = std::make_shared<PlotArgs>();
  CLI::App* plot = app.add_subcommand("plot-curves", "the fig. 7 learning curves of several training runs in one plot "
                                                     "(e.g. every seed of scripts/make_pusher_model --seeds)");
  plot->add_option("runs", plot_args->runs, "metrics.csv files of train-pusher runs, each as LABEL=FILE or FILE (at most 6)")
      ->required();
  plot->add_option("--config", plot_args->config, "the runs' training config, for its rewards (default assets/config/pusher.json)");
  plot->add_option("--title", plot_args->title, "title of the first panel");
  plot->add_option("--out", plot_args->out, "png to write")->required();
  plot->callback([plot_args] { RunPlot(*plot_args); });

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
