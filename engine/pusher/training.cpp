#include "engine/pusher/training.h"

#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/distributed/group.h"
#include "engine/plot/plot.h"
#include "engine/push/push_executor.h"
#include "engine/pusher/push_env.h"
#include "engine/rl/metrics.h"
#include "engine/rl/trainer.h"

namespace pushtamp::pusher {

namespace fs = std::filesystem;

namespace {

// the rows of metrics.csv as columns by header name
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::string> lines;
  int Column(const std::string& name, const std::string& file) const {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    throw FileError(file, "no column '" + name + "'");
  }
};

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

// complete rows only: a line cut by a kill (too few cells, or no number) is dropped
Csv ReadCsv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path.string(), "cannot read the metrics");
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) throw FileError(path.string(), "empty metrics file");
  csv.header = Split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = Split(line);
    if (cells.size() != csv.header.size()) continue;
    std::vector<double> row;
    try {
      for (const std::string& c : cells) row.push_back(std::stod(c));
    } catch (const std::exception&) {
      continue;
    }
    csv.rows.push_back(std::move(row));
    csv.lines.push_back(line);
  }
  return csv;
}

// a resumed run keeps only the rows of the updates its checkpoint holds
void TrimMetrics(const fs::path& path, int64_t updates) {
  if (!fs::exists(path)) return;
  const Csv csv = ReadCsv(path);
  const int update = csv.Column("update", path.string());
  std::ostringstream text;
  text << rl::MetricsCsv::header() << '\n';
  for (size_t i = 0; i < csv.rows.size(); ++i) {
    if (csv.rows[i][static_cast<size_t>(update)] <= static_cast<double>(updates)) text << csv.lines[i] << '\n';
  }
  WriteTextFileAtomic(path, text.str());
}

// rewards are only invalid_reward, 0 and solved_reward, so a window's mean return gives its invalid
// pushes per episode exactly: return = invalid_reward * n_invalid + solved_reward * success
double InvalidPushesPerEpisode(double mean_return, double success_rate, double invalid_reward, double solved_reward) {
  return (mean_return - solved_reward * success_rate) / invalid_reward;
}

}  // namespace

void PlotPusherRuns(const std::vector<LabelledMetrics>& runs, const fs::path& png, double invalid_reward,
                    double solved_reward, const std::string& title) {
  const plot::Colour colours[] = {plot::Colour::kBlue, plot::Colour::kRed,    plot::Colour::kGreen,
                                  plot::Colour::kOrange, plot::Colour::kPurple, plot::Colour::kGrey};
  if (runs.empty() || runs.size() > std::size(colours)) {
    throw Error("plot-curves: expected 1 to " + std::to_string(std::size(colours)) + " runs, got " + std::to_string(runs.size()));
  }
  plot::Panel a{title + ": mean episode return", "environment steps", "return (window)", {}};
  plot::Panel b{"invalid pushes per episode", "environment steps", "invalid pushes (window)", {}};
  plot::Panel c{"made solvable", "environment steps", "fraction of episodes (window)", {}};
  for (size_t k = 0; k < runs.size(); ++k) {
    const fs::path& metrics_csv = runs[k].metrics_csv;
    const Csv csv = ReadCsv(metrics_csv);
    const int step = csv.Column("global_step", metrics_csv.string());
    const int ret = csv.Column("mean_return", metrics_csv.string());
    const int success = csv.Column("success_rate", metrics_csv.string());
    const int window = csv.Column("window_episodes", metrics_csv.string());
    // one legend, on the first panel
    plot::Series returns{runs[k].label, {}, {}, {}, {}, colours[k]};
    plot::Series invalid{"", {}, {}, {}, {}, colours[k]};
    plot::Series solvable{"", {}, {}, {}, {}, colours[k]};
    for (const std::vector<double>& r : csv.rows) {
      if (r[static_cast<size_t>(window)] < 1) continue;
      const double x = r[static_cast<size_t>(step)];
      returns.x.push_back(x);
      returns.y.push_back(r[static_cast<size_t>(ret)]);
      invalid.x.push_back(x);
      invalid.y.push_back(InvalidPushesPerEpisode(r[static_cast<size_t>(ret)], r[static_cast<size_t>(success)],
                                                  invalid_reward, solved_reward));
      solvable.x.push_back(x);
      solvable.y.push_back(r[static_cast<size_t>(success)]);
    }
    a.series.push_back(std::move(returns));
    b.series.push_back(std::move(invalid));
    c.series.push_back(std::move(solvable));
  }
  a.legend = runs.size() > 1 && !runs.front().label.empty();
  b.legend = c.legend = false;
  c.y_lo = 0;
  c.y_hi = 1.02;
  plot::SavePng(png, {a, b, c}, 1, 900, 1100);
}

void PlotPusherCurves(const fs::path& metrics_csv, const fs::path& png, double invalid_reward, double solved_reward,
                      const std::string& title) {
  PlotPusherRuns({{"", metrics_csv}}, png, invalid_reward, solved_reward, title);
}

nlohmann::json TrainPusher(const TrainingOptions& o) {
  RegisterPushEnv();
  // every rank of an mpirun collects rollouts; rank 0 alone learns and writes the files
  const distributed::Group& group = distributed::Group::World();
  const bool root = group.is_root();
  const fs::path config_path = o.config.empty() ? AssetPath("config/pusher.json") : o.config;
  rl::TrainConfig config = rl::LoadTrainConfig(config_path.string());
  if (config.env_name != "push") {
    throw FileError(config_path.string(), "env.name is '" + config.env_name + "'; train-pusher trains the 'push' env");
  }
  if (o.seed) config.seed = *o.seed;
  if (o.env_threads) {
    if (*o.env_threads < 1) throw Error("train-pusher: --env-threads must be at least 1");
    config.env_threads = *o.env_threads;
  }
  const int64_t per_update = config.batch_size() * group.size();
  if (o.steps) {
    if (*o.steps < per_update) {
      throw Error("train-pusher: --steps " + std::to_string(*o.steps) + " is less than one rollout (" +
                  std::to_string(per_update) + " steps" +
                  (group.size() > 1 ? " over " + std::to_string(group.size()) + " ranks" : std::string()) + ")");
    }
    config.ppo.total_steps = *o.steps;
  }
  const PushEnvConfig env = ParsePushEnvConfig(config.env_params, config_path.string());
  if (o.out_dir.empty()) throw Error("train-pusher: --out is required");
  if (root) fs::create_directories(o.out_dir);
  const fs::path checkpoint = o.out_dir / "checkpoint.pt", metrics = o.out_dir / "metrics.csv",
                 curves = o.out_dir / "curves.png", policy = o.out_dir / "policy.pt";

  rl::Trainer trainer(config, &group);
  trainer.initialize();
  // rank 0's folder decides (the other ranks may run on machines without it)
  const bool resumed = group.BroadcastFromRoot(root && o.resume && fs::exists(checkpoint) ? "1" : "0") == "1";
  if (resumed) {
    trainer.load_checkpoint(checkpoint);
    if (root) TrimMetrics(metrics, trainer.updates_done());
  }
  std::optional<rl::MetricsCsv> csv;
  if (root) csv.emplace(metrics, resumed);
  const int64_t start_step = trainer.global_step();
  rl::ProgressBar bar(o.progress_out ? *o.progress_out : std::cerr, config.ppo.total_steps - start_step,
                      root && o.progress && o.progress_out);
  const auto t0 = std::chrono::steady_clock::now();
  const long long wall_capped_before = WallCappedSolves(), work_capped_before = WorkCappedSolves();
  const long long transits_capped_before = push::WallCappedTransits();
  rl::Status status = rl::Status::IN_PROGRESS;
  int64_t updates_here = 0;
  while (trainer.updates_done() < trainer.num_updates()) {
    const int64_t step_before = trainer.global_step();
    status = trainer.step();
    const rl::UpdateMetrics& m = trainer.history().back();
    // rank 0 writes; a failure there stops every rank
    std::string error;
    if (root) {
      try {
        csv->write(m);
        // a snapshot before the checkpoint: a kill between the two redoes the update and rewrites it
        if (o.snapshot_every_steps > 0 &&
            trainer.global_step() / o.snapshot_every_steps > step_before / o.snapshot_every_steps) {
          trainer.export_policy(o.out_dir / "snapshots" / ("policy-" + std::to_string(trainer.global_step()) + ".pt"));
        }
        trainer.save_checkpoint(checkpoint);
      } catch (const std::exception& e) {
        if (group.size() == 1) throw;
        error = e.what();
      }
    }
    if (!group.AllOk(error.empty())) {
      throw Error(error.empty() ? "train-pusher: rank 0 could not write its outputs (its message says why)" : error);
    }
    ++updates_here;
    const double invalid =
        InvalidPushesPerEpisode(m.mean_return, m.success_rate, env.reward.invalid_reward, env.reward.solved_reward);
    std::ostringstream info;
    info << std::fixed << std::setprecision(2) << "return " << m.mean_return << " | solvable " << m.success_rate
         << " | invalid " << invalid << " | " << std::setprecision(1) << m.steps_per_s << " steps/s";
    bar.update(m.global_step - start_step, info.str());
    if (status != rl::Status::IN_PROGRESS) break;
    if (o.stop_after_updates && updates_here >= *o.stop_after_updates) break;
  }
  bar.finish();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (root) {
    trainer.export_policy(policy);
    PlotPusherCurves(metrics, curves, env.reward.invalid_reward, env.reward.solved_reward,
                     "pusher ppo, seed " + std::to_string(config.seed));
  }
  // the clock's decisions of every rank
  long long capped[3] = {WallCappedSolves() - wall_capped_before, WorkCappedSolves() - work_capped_before,
                         push::WallCappedTransits() - transits_capped_before};
  if (group.size() > 1) {
    const std::vector<std::string> counts =
        group.GatherToRoot(nlohmann::json{capped[0], capped[1], capped[2]}.dump());
    capped[0] = capped[1] = capped[2] = 0;
    for (const std::string& c : counts) {
      const nlohmann::json j = nlohmann::json::parse(c);
      for (int i = 0; i < 3; ++i) capped[i] += j[static_cast<size_t>(i)].get<long long>();
    }
  }

  const rl::UpdateMetrics last = trainer.history().empty() ? rl::UpdateMetrics{} : trainer.history().back();
  nlohmann::json r;
  r["config"] = config_path.string();
  r["seed"] = config.seed;
  r["ranks"] = group.size();
  r["total_steps"] = config.ppo.total_steps;
  r["steps_trained"] = trainer.global_step();
  r["updates"] = trainer.updates_done();
  r["finished"] = trainer.updates_done() >= trainer.num_updates();
  r["resumed_from_step"] = resumed ? start_step : 0;
  r["status"] = ToString(status);
  r["window_episodes"] = last.window_episodes;
  r["window_mean_return"] = last.mean_return;
  r["window_made_solvable"] = last.success_rate;
  r["window_invalid_pushes_per_episode"] =
      InvalidPushesPerEpisode(last.mean_return, last.success_rate, env.reward.invalid_reward, env.reward.solved_reward);
  r["window_mean_pushes"] = last.mean_length;
  r["wall_s"] = wall_s;
  // rewards the wall clock decided (0: every reward was the counted verdict's), every rank's
  r["wall_capped_solves"] = capped[0];
  r["work_capped_solves"] = capped[1];
  // pushes whose transit the wall-clock safety cap cut: their -2 (or not) may be the clock's
  r["wall_capped_transits"] = capped[2];
  r["steps_per_s"] = wall_s > 0 ? static_cast<double>(trainer.global_step() - start_step) / wall_s : 0.0;
  r["policy_parameters"] = trainer.policy().num_parameters();
  if (o.snapshot_every_steps > 0) r["snapshots"] = (o.out_dir / "snapshots").string();
  r["files"] = {{"metrics", metrics.string()},
                {"curves", curves.string()},
                {"checkpoint", checkpoint.string()},
                {"policy", policy.string()}};
  return r;
}

}  // namespace pushtamp::pusher
