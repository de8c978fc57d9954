#pragma once

// the push env's settings: the "env" block of a pusher training config (assets/config/pusher.json)
// and the reward. apart from the env so that the parser builds (and is fuzzed, tests/fuzz) alone.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pushtamp::pusher {

struct RewardConfig {
  double tau_s = 1.0;            // the solver's tolerant time (eq. 3); caps the solve, TIMEOUT = not solvable
  float invalid_reward = -2.0F;  // r_v for an invalid push (eq. 2)
  float solved_reward = 10.0F;   // r_s when the solver then solves (eq. 3)
};

struct PushEnvConfig {
  std::vector<std::string> datasets;  // json lines of unsolvable start scenes (pushtamp dataset)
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
