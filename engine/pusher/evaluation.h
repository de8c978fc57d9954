#pragma once

// a pusher on fresh unsolvable scenes (pushtamp eval-pusher): start scenes are generated from a
// seed with the dataset's generator and filter (solvable ones are skipped, paper fig. 4), then
// one PushEpisode each, up to max_pushes
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/pusher/push_oracle.h"
#include "engine/pusher/pusher.h"

namespace pushtamp::pusher {

struct EvaluationOptions {
  PusherOptions pusher;
  std::string generator = "interlock";
  int blocks = 5;
  int scenes = 200;
  uint64_t seed = 1000000;
  int max_pushes = 10;
  double tau_work = RewardConfig{}.tau_work;  // the verdict's counted budget (RewardConfig)
  double tau_s = RewardConfig{}.tau_s;        // its wall-clock cap
  Eigen::Vector2d region_m = Eigen::Vector2d::Zero();  // centre region for the generator (0 = default)
  int jobs = 2;                                        // worker threads, each with its own gl context
  std::filesystem::path out_dir;                       // episodes.csv and summary.json ("" = none)
  bool progress = true;
  std::ostream* progress_out = nullptr;
};

struct EpisodeRecord {
  uint64_t seed = 0;
  bool made_solvable = false;
  int pushes = 0;
  int invalid_pushes = 0;
  float episode_return = 0.0F;
  double seconds = 0.0;
};

// throws pushtamp::Error for bad options (naming the option)
nlohmann::json EvaluatePusher(const EvaluationOptions& options, std::vector<EpisodeRecord>* records = nullptr);

}  // namespace pushtamp::pusher
