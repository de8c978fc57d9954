#pragma once

// the push env's settings: the "env" block of a pusher training config (assets/config/pusher.json)
// and the reward. apart from the env so that the parser builds (and is fuzzed, tests/fuzz) alone.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pushtamp::pusher {

struct RewardConfig {
  // eq. 3's tolerance tau: the paper gives the solver tau_s seconds; here the verdict is decided
  // by a counted budget of solver work (search + sample units, tamp::AlgorithmOptions::work_limit),
  // so the same push earns the same reward at any load. a solve that spends it is not solvable.
  double tau_work = 100000.0;
  // a wall-clock cap on each solve, only there so that nothing runs unbounded. a solve it stops
  // had its reward decided by the clock: solve.stats.wall_capped, counted by WallCappedSolves()
  double tau_s = 20.0;
  float invalid_reward = -2.0F;  // r_v for an invalid push (eq. 2)
  float solved_reward = 10.0F;   // r_s when the solver then solves (eq. 3)
};

struct PushEnvConfig {
  std::vector<std::string> datasets;  // json lines of unsolvable start scenes (pushtamp dataset)
  // or, instead of datasets, start scenes made at each reset by this generator ("uniform",
  // "interlock", "cluster" or "dropped", scene_defaults.json) from a seed the env's generator draws
  std::string generator;
  int blocks = 5;  // cubes per generated scene
  RewardConfig reward;
  int max_pushes = 10;
  // a start scene is solved first and skipped when the solver solves it (paper fig. 4): the
  // dataset may have been made by another solver version
  bool skip_solvable_starts = true;
  std::string push_config, motion_config, camera_config, tamp_config;  // "" = assets/config defaults
};

// reads the env block of a training config (the fields above, plus "name"); errors name source
PushEnvConfig ParsePushEnvConfig(const nlohmann::json& params, const std::string& source);

}  // namespace pushtamp::pusher
