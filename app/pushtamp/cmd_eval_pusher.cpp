// pushtamp eval-pusher: a pusher on fresh unsolvable scenes, made-solvable rate and pushes
#include <cstdio>
#include <iostream>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"
#include "engine/pusher/evaluation.h"

namespace pushtamp::app {

namespace {

struct EvalArgs {
  std::string pusher = "learned", policy, generator = "interlock", out, region;
  int blocks = 5, scenes = 200, max_pushes = 10, jobs = 2;
  unsigned long long seed = 1000000;
  double tau_s = pusher::RewardConfig{}.tau_s, tau_work = pusher::RewardConfig{}.tau_work;
  bool sample = false, json = false, no_progress = false;
};

void Run(const EvalArgs& a) {
  pusher::EvaluationOptions o;
  o.pusher.kind = a.pusher;
  o.pusher.policy = a.policy;
  o.pusher.sample = a.sample;
  o.generator = a.generator;
  o.blocks = a.blocks;
  o.scenes = a.scenes;
  o.seed = a.seed;
  o.max_pushes = a.max_pushes;
  o.tau_s = a.tau_s;
  o.tau_work = a.tau_work;
  o.jobs = a.jobs;
  o.out_dir = a.out;
  o.progress = !a.no_progress;
  o.progress_out = &std::cerr;
  if (!a.region.empty()) o.region_m = ParseRegion(a.region, "--region");
  const nlohmann::json r = pusher::EvaluatePusher(o);
  PrintResult(a.json, r, [&] {
    std::printf("%s pusher on %d unsolvable %s scenes of %d blocks (seeds from %llu, %d solvable ones skipped):\n",
                a.pusher.c_str(), a.scenes, a.generator.c_str(), a.blocks, a.seed, r["skipped_solvable"].get<int>());
    std::printf("  made solvable %d (%.1f %%) within %d pushes, %.2f pushes on average when made solvable\n",
                r["made_solvable"].get<int>(), 100 * r["made_solvable_fraction"].get<double>(), a.max_pushes,
                r["mean_pushes"].get<double>());
    std::printf("  %.2f invalid pushes per episode; %.1f s\n", r["invalid_pushes_per_episode"].get<double>(),
                r["seconds"].get<double>());
  });
  const long long capped = r["wall_capped_solves"].get<long long>();
  if (capped > 0) {
    std::fprintf(stderr, "eval-pusher: WARNING: %lld solve(s) hit the wall-clock cap (--tau %.3g s): their verdicts "
                 "depend on this machine's load; raise --tau\n", capped, a.tau_s);
  }
  const long long transits = r["wall_capped_transits"].get<long long>();
  if (transits > 0) {
    std::fprintf(stderr, "eval-pusher: WARNING: %lld push transit(s) hit the wall-clock safety cap (push.json "
                 "transit_wall_cap_s): their Valid_i depends on this machine's load\n", transits);
  }
}

}  // namespace

void RegisterEvalPusherCommand(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand("eval-pusher", "a pusher on fresh unsolvable scenes: how often it makes them solvable");
  cmd->add_option("--pusher", args->pusher, "learned (default), random or heuristic")
      ->check(CLI::IsMember({"learned", "random", "heuristic"}));
  cmd->add_option("--policy", args->policy, "policy file for the learned pusher (default assets/models/pusher-5cubes.pt)");
  cmd->add_flag("--sample", args->sample, "learned: draw each push from the policy instead of the most likely one");
  cmd->add_option("--generator", args->generator, "interlock (default), uniform, cluster, dropped or authors (the paper's fig. 9 scenes)")
      ->check(CLI::IsMember({"uniform", "interlock", "cluster", "dropped", "authors"}));
  cmd->add_option("--region", args->region, "generator centre region X,Y in metres (default scene_defaults.json)");
  cmd->add_option("--blocks", args->blocks, "blocks per scene")->check(CLI::Range(1, 8));
  cmd->add_option("--scenes", args->scenes, "unsolvable scenes to evaluate")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "seed of the first candidate scene");
  cmd->add_option("--max-pushes", args->max_pushes, "pushes per episode")->check(CLI::PositiveNumber);
  cmd->add_option("--tau-work", args->tau_work, "the verdict's budget: solver work (search + sample units) per verdict")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--tau", args->tau_s, "wall-clock cap per verdict, seconds (a verdict it decides is counted and warned of)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--jobs", args->jobs, "worker threads")->check(CLI::PositiveNumber);
  cmd->add_option("--out", args->out, "write episodes.csv and summary.json here");
  cmd->add_flag("--no-progress", args->no_progress, "no progress bar");
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
