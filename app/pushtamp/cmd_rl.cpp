// pushtamp rl-selftest: train ppo on a reference task (cartpole with the mlp, gridpush with the
// cnn) and judge it against the config's solve criterion. exits 1 when the run did not solve it.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/rl/selftest.h"

namespace pushtamp::app {

namespace {

struct RlArgs {
  std::string env;
  std::string config;
  long long seed = -1;
  long long steps = -1;
  std::string out;
  std::string resume;
  int eval_episodes = 100;
  bool json = false;
  bool no_progress = false;
};

void RunRlSelftest(const RlArgs& a) {
  rl::SelftestOptions o;
  o.env = a.env;
  o.config = a.config;
  if (a.seed >= 0) o.seed = static_cast<uint64_t>(a.seed);
  if (a.steps >= 0) o.steps = a.steps;
  o.out_dir = a.out;
  o.resume = a.resume;
  o.eval_episodes = a.eval_episodes;
  // the bar goes to stderr, and only on a terminal, so --json output stays one clean object
  o.progress = !a.no_progress && isatty(STDERR_FILENO);
  o.progress_out = &std::cerr;
  const nlohmann::json r = rl::RunSelftest(o);
  PrintResult(a.json, r, [&] {
    const bool success = r["solve_metric"] == "success";
    std::printf("pushtamp rl-selftest: ppo on %s, seed %llu (%s)\n", r["env"].get<std::string>().c_str(),
                static_cast<unsigned long long>(r["seed"].get<uint64_t>()), r["config"].get<std::string>().c_str());
    std::printf("  trained %lld steps in %lld updates, %.1f s, %.0f steps/s\n",
                static_cast<long long>(r["steps_trained"].get<int64_t>()),
                static_cast<long long>(r["updates"].get<int64_t>()), r["wall_s"].get<double>(),
                r["steps_per_s"].get<double>());
    if (success) {
      std::printf("  success rate over the last %d episodes: %.3f (target %.3f)\n", r["solve_window"].get<int>(),
                  r["final_window_success_rate"].get<double>(), r["solve_threshold"].get<double>());
    } else {
      std::printf("  mean return over the last %d episodes: %.1f (target %.1f)\n", r["solve_window"].get<int>(),
                  r["final_window_mean_return"].get<double>(), r["solve_threshold"].get<double>());
    }
    if (r["solved"].get<bool>()) {
      std::printf("  SOLVED at step %lld\n", static_cast<long long>(r["solved_at_step"].get<int64_t>()));
    } else {
      std::printf("  NOT solved within %lld steps\n", static_cast<long long>(r["total_steps"].get<int64_t>()));
    }
    const auto& e = r["eval_greedy"];
    std::printf("  greedy evaluation, %d fresh episodes: mean return %.2f, success rate %.3f\n", e["episodes"].get<int>(),
                e["mean_return"].get<double>(), e["success_rate"].get<double>());
    if (r.contains("files")) {
      for (const auto& [name, path] : r["files"].items()) std::printf("  %-15s %s\n", name.c_str(), path.get<std::string>().c_str());
    }
  });
  if (!r["passed"].get<bool>()) throw ExitStatus{1};
}

}  // namespace

void RegisterRlCommand(CLI::App& app) {
  auto args = std::make_shared<RlArgs>();
  CLI::App* cmd = app.add_subcommand("rl-selftest", "train ppo on a reference task and check that it solves it");
  cmd->add_option("--env", args->env, "cartpole (mlp) or gridpush (cnn)")
      ->required()
      ->check(CLI::IsMember({"cartpole", "gridpush"}));
  cmd->add_option("--config", args->config, "hyper-parameter json (default assets/config/rl/<env>_ppo.json)");
  cmd->add_option("--seed", args->seed, "seed (default: the config's)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--steps", args->steps, "environment steps to train at most (default: the config's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", args->out, "write metrics.csv, learning_curve.png, checkpoint.pt and policy.pt here");
  cmd->add_option("--resume", args->resume, "continue from this checkpoint.pt (same config and seed)");
  cmd->add_option("--eval-episodes", args->eval_episodes, "greedy evaluation episodes after training")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-progress", args->no_progress, "no progress bar");
  cmd->add_flag("--json", args->json, "print the result as one json object");
  cmd->callback([args] { RunRlSelftest(*args); });
}

}  // namespace pushtamp::app
