#include "engine/pusher/evaluation.h"

#include <atomic>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/push/push_executor.h"
#include "engine/pusher/push_episode.h"
#include "engine/rl/metrics.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/dropped_scene.h"

namespace pushtamp::pusher {

namespace {

// a scene seed tried: skipped (solvable at once) or an episode
struct Trial {
  bool skipped = false;
  // the generator could not make the seed's scene (the cluster generator gives up after 200
  // attempts for some seeds): skipped like a solvable one, counted apart
  std::string unplaceable;
  EpisodeRecord record;
};

}  // namespace

nlohmann::json EvaluatePusher(const EvaluationOptions& o, std::vector<EpisodeRecord>* records) {
  if (o.scenes < 1) throw Error("eval-pusher: --scenes must be >= 1");
  if (o.blocks < 1 || o.blocks > 8) throw Error("eval-pusher: --blocks must be in 1..8");
  if (o.max_pushes < 1) throw Error("eval-pusher: --max-pushes must be >= 1");
  if (o.jobs < 1) throw Error("eval-pusher: --jobs must be >= 1");
  scene::GeneratorConfig generator = scene::DefaultGeneratorConfig();
  if (o.region_m.x() > 0 && o.region_m.y() > 0) generator.centre_region_m = o.region_m;
  const PusherGeometry geometry = PusherGeometry::Default();
  // fail on a bad pusher or policy now, before any thread starts
  MakePusher(o.pusher, geometry);

  auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::LoadDefault());
  const tamp::BinPickingFiles files = tamp::BinPickingFiles::LoadDefault();
  const tamp::TampConfig tamp_config = tamp::DefaultTampConfig();
  const motion::MotionConfig motion = motion::DefaultMotionConfig();
  const push::PushConfig push_config = push::DefaultPushConfig();
  const perception::ObservationConfig observation = perception::DefaultObservationConfig();
  RewardConfig reward;
  reward.tau_s = o.tau_s;
  reward.tau_work = o.tau_work;
  const long long wall_capped_before = WallCappedSolves(), work_capped_before = WorkCappedSolves();
  const long long transits_capped_before = push::WallCappedTransits();

  // seeds are handed out in order; the result is the first `scenes` unsolvable seeds, whatever
  // the number of workers
  std::mutex mutex;
  std::map<uint64_t, Trial> trials;
  uint64_t next_seed = o.seed;
  int unsolvable_done = 0;
  const uint64_t max_seeds = static_cast<uint64_t>(o.scenes) * 100;
  std::exception_ptr error;
  rl::ProgressBar bar(o.progress_out ? *o.progress_out : std::cerr, o.scenes, o.progress && o.progress_out);
  const auto t0 = std::chrono::steady_clock::now();

  auto worker = [&] {
    try {
      const tamp::Solver solver(*model, files, tamp_config, motion);
      PushOracle oracle(model, push_config, motion, observation, solver, reward);
      std::unique_ptr<Pusher> pusher = MakePusher(o.pusher, geometry);
      for (;;) {
        uint64_t seed;
        {
          std::lock_guard<std::mutex> lock(mutex);
          // enough unsolvable scenes among the seeds below next_seed: stop
          int below = 0;
          for (const auto& [s, t] : trials) below += t.skipped ? 0 : 1;
          if (error || below >= o.scenes || next_seed - o.seed >= max_seeds) return;
          seed = next_seed++;
        }
        const auto t_scene = std::chrono::steady_clock::now();
        Trial trial;
        trial.record.seed = seed;
        std::optional<scene::Scene> start;
        try {
          start = sim::GenerateScene(o.generator, o.blocks, seed, generator);
        } catch (const Error& e) {
          trial.skipped = true;
          trial.unplaceable = e.what();
        }
        PushEpisode episode(oracle, *pusher, o.max_pushes, seed);
        if (start && episode.initialize(*start) == StepStatus::SOLVED) {
          trial.skipped = true;
        } else if (start) {
          episode.run();
          trial.record.made_solvable = episode.status() == StepStatus::SOLVED;
          trial.record.pushes = static_cast<int>(episode.pushes().size());
          trial.record.invalid_pushes = episode.invalid_pushes();
          trial.record.episode_return = episode.episode_return();
        }
        trial.record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_scene).count();
        std::lock_guard<std::mutex> lock(mutex);
        trials[seed] = trial;
        if (!trial.skipped) bar.update(++unsolvable_done, "scene seed " + std::to_string(seed));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < o.jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  bar.finish();
  if (error) std::rethrow_exception(error);

  // the first `scenes` unsolvable seeds in seed order
  std::vector<EpisodeRecord> kept;
  int skipped = 0;
  std::vector<uint64_t> unplaceable;
  std::string first_unplaceable;
  for (const auto& [seed, t] : trials) {
    if (static_cast<int>(kept.size()) >= o.scenes) break;
    if (!t.unplaceable.empty()) {
      if (unplaceable.empty()) first_unplaceable = t.unplaceable;
      unplaceable.push_back(seed);
    } else if (t.skipped) {
      ++skipped;
    } else {
      kept.push_back(t.record);
    }
  }
  if (static_cast<int>(kept.size()) < o.scenes) {
    throw Error("eval-pusher: only " + std::to_string(kept.size()) + " unsolvable scenes among " +
                std::to_string(max_seeds) + " seeds from " + std::to_string(o.seed) +
                (unplaceable.empty() ? std::string()
                                     : " (" + std::to_string(unplaceable.size()) + " could not be made; the first: " +
                                           first_unplaceable + ")"));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int made = 0, invalid = 0, pushes_made = 0;
  for (const EpisodeRecord& r : kept) {
    made += r.made_solvable ? 1 : 0;
    invalid += r.invalid_pushes;
    pushes_made += r.made_solvable ? r.pushes : 0;
  }
  nlohmann::json j;
  j["pusher"] = o.pusher.kind;
  if (o.pusher.kind == "learned") j["policy"] = o.pusher.policy.empty() ? DefaultPolicyPath() : o.pusher.policy;
  j["sample"] = o.pusher.sample;
  j["generator"] = o.generator;
  j["region_m"] = {generator.centre_region_m.x(), generator.centre_region_m.y()};
  j["blocks"] = o.blocks;
  j["seed"] = o.seed;
  j["max_pushes"] = o.max_pushes;
  j["tau_work"] = o.tau_work;
  j["tau_s"] = o.tau_s;
  // solves whose verdict the wall clock decided (0: the result does not depend on the load). other
  // oracles of this process would count too; eval-pusher runs none
  j["wall_capped_solves"] = WallCappedSolves() - wall_capped_before;
  j["work_capped_solves"] = WorkCappedSolves() - work_capped_before;
  // pushes whose transit the wall-clock safety cap cut (push.json transit_wall_cap_s): their
  // Valid_i may be the clock's (0: every Valid_i was the check budget's)
  j["wall_capped_transits"] = push::WallCappedTransits() - transits_capped_before;
  j["scenes"] = o.scenes;
  j["skipped_solvable"] = skipped;
  // seeds whose scene the generator could not make, skipped (the next seed is drawn instead)
  j["unplaceable_seeds"] = unplaceable;
  j["made_solvable"] = made;
  j["made_solvable_fraction"] = static_cast<double>(made) / o.scenes;
  j["mean_pushes"] = made > 0 ? static_cast<double>(pushes_made) / made : 0.0;
  j["invalid_pushes_per_episode"] = static_cast<double>(invalid) / o.scenes;
  j["seconds"] = seconds;
  j["jobs"] = o.jobs;

  if (!o.out_dir.empty()) {
    std::filesystem::create_directories(o.out_dir);
    std::ostringstream csv;
    csv << "seed,made_solvable,pushes,invalid_pushes,return,seconds\n";
    for (const EpisodeRecord& r : kept) {
      csv << r.seed << ',' << (r.made_solvable ? 1 : 0) << ',' << r.pushes << ',' << r.invalid_pushes << ','
          << r.episode_return << ',' << std::setprecision(4) << r.seconds << '\n';
    }
    WriteTextFileAtomic(o.out_dir / "episodes.csv", csv.str());
    WriteTextFileAtomic(o.out_dir / "summary.json", j.dump(2) + "\n");
    j["files"] = {{"episodes", (o.out_dir / "episodes.csv").string()}, {"summary", (o.out_dir / "summary.json").string()}};
  }
  if (records) *records = kept;
  return j;
}

}  // namespace pushtamp::pusher
