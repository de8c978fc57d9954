// pushtamp evaluate: the paper's fig. 9 on our system (solver alone vs the hybrid with each pusher)
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"
#include "engine/hybrid/evaluation.h"

namespace pushtamp::app {

namespace {

struct EvaluateArgs {
  std::string blocks = "4,5,6,7,8", methods = "solver,learned,random,heuristic", policy, out, generator = "uniform", tamp_config,
              observe = "truth";
  std::string execution;
  int scenes = 100, jobs = 1, max_pushes = 10;
  double budget_s = 20.0;
  unsigned long long seed = 0;
  bool json = false, no_progress = false, save_scenes = false;
};

void Run(const EvaluateArgs& a) {
  hybrid::EvaluateOptions o;
  o.blocks.clear();
  for (double b : ParseNumberList(a.blocks, "--blocks")) {
    if (b != std::floor(b)) throw Error("--blocks: expected whole numbers, got " + std::to_string(b));
    o.blocks.push_back(static_cast<int>(b));
  }
  o.methods = ParseWordList(a.methods);
  o.scenes = a.scenes;
  o.policy = a.policy;
  o.budget_s = a.budget_s;
  o.max_pushes = a.max_pushes;
  o.seed = a.seed;
  o.jobs = a.jobs;
  o.generator = a.generator;
  o.execution = a.execution;
  o.tamp_config = a.tamp_config;
  o.observe = a.observe;
  o.out_dir = a.out;
  o.save_scenes = a.save_scenes;
  o.progress = !a.no_progress;
  o.progress_out = &std::cerr;
  const nlohmann::json r = hybrid::Evaluate(o);
  // under mpirun only rank 0 has the results (and prints them)
  if (!r.value("root", true)) return;
  const nlohmann::json printed = {{"success", r["success"]},          {"success_95ci", r["success_95ci"]},
                                  {"regions_m", r["regions_m"]},      {"scenes", r["scenes"]},
                                  {"seconds", r["seconds"]},          {"paper_fig9", r["paper_fig9"]},
                                  {"files", r["files"]},              {"longest_run_s", r["longest_run_s"]},
                                  {"wall_capped_runs", r["wall_capped_runs"]},
                                  {"wall_capped_transit_runs", r["wall_capped_transit_runs"]},
                                  {"mean_pushes_when_successful", r["mean_pushes_when_successful"]},
                                  {"observe", r["observe"]},
                                  {"success_means", r["success_means"]},
                                  {"max_pose_error_m", r["max_pose_error_m"]},
                                  {"max_rotation_error_rad", r["max_rotation_error_rad"]},
                                  {"perception_failed_runs", r["perception_failed_runs"]}};
  PrintResult(a.json, printed, [&] {
    std::printf("success ratio, %d scenes per count (%s):\n", a.scenes, r["success_means"].get<std::string>().c_str());
    std::printf("%-10s", "cubes");
    for (int b : o.blocks) std::printf("%8d", b);
    std::printf("\n");
    for (const std::string& m : o.methods) {
      std::printf("%-10s", m.c_str());
      for (int b : o.blocks) std::printf("%8.2f", r["success"][m][std::to_string(b)].get<double>());
      std::printf("\n");
    }
    std::printf("%-10s", "region m");
    for (int b : o.blocks) {
      const auto& side = r["regions_m"][std::to_string(b)];
      if (side.is_null()) std::printf("%8s", "-");
      else std::printf("%8.2f", side.get<double>());
    }
    if (a.observe == "depth") {
      std::printf("\nobserved from depth: largest pose error %.2f mm, %.2f deg; %d run(s) failed on perception",
                  1000.0 * r["max_pose_error_m"].get<double>(), r["max_rotation_error_rad"].get<double>() * 180.0 / M_PI,
                  r["perception_failed_runs"].get<int>());
    }
    std::printf("\n%.1f s; %s\n", r["seconds"].get<double>(), r["files"]["plot"].get<std::string>().c_str());
  });
  const int capped = r["wall_capped_runs"].get<int>();
  if (capped > 0) {
    std::fprintf(stderr, "evaluate: WARNING: %d run(s) ended on the %.3g s wall-clock budget (TIMEOUT in results.csv) "
                 "or had a push transit cut by the wall-clock safety cap (%d, transit_wall_capped in results.csv): "
                 "their results depend on this machine's load\n", capped, a.budget_s,
                 r["wall_capped_transit_runs"].get<int>());
  }
}

}  // namespace

void RegisterEvaluateCommand(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate", "fig. 9: the solver alone against the hybrid planner with each pusher");
  cmd->add_option("--blocks", args->blocks, "cube counts, e.g. 4,5,6,7,8");
  cmd->add_option("--scenes", args->scenes, "scenes per count")->check(CLI::PositiveNumber);
  cmd->add_option("--methods", args->methods, "solver, learned, random, heuristic (comma separated)");
  cmd->add_option("--policy", args->policy, "policy file for the learned pusher (default the shipped model)");
  cmd->add_option("--budget", args->budget_s, "seconds per scene for everything")->check(CLI::PositiveNumber);
  cmd->add_option("--max-pushes", args->max_pushes, "most pushes per scene")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "seed of the scenes");
  cmd->add_option("--generator", args->generator,
                  "uniform (default: apart, in the smallest square that holds them), dropped (released one by one over "
                  "the 0.10 m square and settled), cluster (side by side) or authors (the paper's fig. 9 scenes: "
                  "spawned at once, overlapping, settled)")
      ->check(CLI::IsMember({"uniform", "dropped", "cluster", "authors"}));
  cmd->add_option("--observe", args->observe,
                  "truth (default: plan on the true scene) or depth (plan on the scene estimated from noisy depth renders, "
                  "again after every push; pushes and the execution run in the true scene)")
      ->check(CLI::IsMember({"truth", "depth"}));
  cmd->add_option("--jobs", args->jobs, "worker processes (under mpirun: 1 per rank, use -np)")->check(CLI::PositiveNumber);
  cmd->add_option("--out", args->out, "results.csv, summary.json, success.png (and shards/ to resume)")->required();
  cmd->add_option("--execution", args->execution,
                  "physical or kinematic (default: assets/config/execute.json's mode), or none: not executed, success is "
                  "a plan found (the authors' criterion)")
      ->check(CLI::IsMember({"physical", "kinematic", "none"}));
  cmd->add_option("--tamp-config", args->tamp_config,
                  "the solver's settings (default assets/config/tamp.json; assets/config/tamp-authors.json is the "
                  "authors' solver as a configuration)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--save-scenes", args->save_scenes,
                "write each scene as its runs got it (settled) to OUT/scenes/CUBES-SEED.json (rerun one with pushtamp hybrid)");
  cmd->add_flag("--no-progress", args->no_progress, "no progress bar");
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
