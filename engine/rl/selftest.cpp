#include "engine/rl/selftest.h"

#include <chrono>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/rl/metrics.h"

namespace pushtamp::rl {

std::filesystem::path DefaultConfigPath(const std::string& env) {
  if (env != "cartpole" && env != "gridpush") {
    throw Error("rl selftest: unknown env '" + env + "' (expected cartpole or gridpush)");
  }
  return AssetPath("config/rl/" + env + "_ppo.json");
}

nlohmann::json RunSelftest(const SelftestOptions& o) {
  const std::filesystem::path config_path = o.config.empty() ? DefaultConfigPath(o.env) : o.config;
  TrainConfig config = LoadTrainConfig(config_path.string());
  if (config.env_name != o.env) {
    throw FileError(config_path.string(), "config is for env '" + config.env_name + "', not '" + o.env + "'");
  }
  if (o.seed) config.seed = *o.seed;
  if (o.steps) {
    if (*o.steps < config.batch_size()) {
      throw Error("rl selftest: --steps " + std::to_string(*o.steps) + " is less than one rollout (" +
                  std::to_string(config.batch_size()) + " steps)");
    }
    config.ppo.total_steps = *o.steps;
  }

  Trainer trainer(config);
  trainer.initialize();
  const bool resumed = !o.resume.empty();
  if (resumed) trainer.load_checkpoint(o.resume);

  std::optional<MetricsCsv> csv;
  if (!o.out_dir.empty()) csv.emplace(o.out_dir / "metrics.csv", resumed);
  ProgressBar bar(o.progress_out ? *o.progress_out : std::cerr, config.ppo.total_steps, o.progress && o.progress_out);
  const bool success_metric = config.solve.metric == "success";
  std::vector<double> xs, ys;
  const auto t0 = std::chrono::steady_clock::now();
  const int64_t start_step = trainer.global_step();

  const Status status = trainer.train([&](const UpdateMetrics& m) {
    if (csv) csv->write(m);
    if (!o.out_dir.empty()) trainer.save_checkpoint(o.out_dir / "checkpoint.pt");
    xs.push_back(static_cast<double>(m.global_step));
    ys.push_back(success_metric ? m.success_rate : m.mean_return);
    std::ostringstream info;
    info << std::fixed << std::setprecision(success_metric ? 3 : 1) << (success_metric ? "success " : "return ")
         << ys.back() << " | " << std::setprecision(0) << m.steps_per_s << " steps/s";
    bar.update(m.global_step, info.str());
  });
  bar.finish();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const EvalResult eval = trainer.evaluate(o.eval_episodes, /*greedy=*/true, config.seed + 1000003ULL);
  const UpdateMetrics last = trainer.history().empty() ? UpdateMetrics{} : trainer.history().back();

  nlohmann::json r;
  r["env"] = config.env_name;
  r["config"] = config_path.string();
  r["seed"] = config.seed;
  r["total_steps"] = config.ppo.total_steps;
  r["steps_trained"] = trainer.global_step();
  r["updates"] = trainer.updates_done();
  r["status"] = ToString(status);
  r["solved"] = trainer.solved();
  r["solved_at_step"] = trainer.solved_at_step();
  r["solve_metric"] = config.solve.metric;
  r["solve_threshold"] = config.solve.threshold;
  r["solve_window"] = config.solve.window;
  r["final_window_mean_return"] = last.mean_return;
  r["final_window_success_rate"] = last.success_rate;
  r["eval_greedy"] = {{"episodes", eval.episodes},
                      {"mean_return", eval.mean_return},
                      {"mean_length", eval.mean_length},
                      {"success_rate", eval.success_rate}};
  r["wall_s"] = wall_s;
  r["steps_per_s"] = wall_s > 0 ? static_cast<double>(trainer.global_step() - start_step) / wall_s : 0.0;
  r["policy_parameters"] = trainer.policy().num_parameters();
  r["passed"] = trainer.solved();

  if (!o.out_dir.empty()) {
    PlotOptions plot;
    plot.title = config.env_name + " ppo, seed " + std::to_string(config.seed);
    plot.y_label = success_metric ? "success rate (last " + std::to_string(config.solve.window) + " episodes)"
                                  : "mean return (last " + std::to_string(config.solve.window) + " episodes)";
    plot.threshold = config.solve.threshold;
    PlotLearningCurve(o.out_dir / "learning_curve.png", xs, ys, plot);
    trainer.save_checkpoint(o.out_dir / "checkpoint.pt");
    trainer.export_policy(o.out_dir / "policy.pt");
    r["files"] = {{"metrics", (o.out_dir / "metrics.csv").string()},
                  {"learning_curve", (o.out_dir / "learning_curve.png").string()},
                  {"checkpoint", (o.out_dir / "checkpoint.pt").string()},
                  {"policy", (o.out_dir / "policy.pt").string()}};
  }
  return r;
}

}  // namespace pushtamp::rl
