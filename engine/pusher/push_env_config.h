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

// one source of start scenes in the mix ("starts" of the env block): a dataset (its scenes drawn
// evenly), or a generator whose scenes of each count in `blocks` are made from drawn seeds
struct StartSource {
  std::vector<std::string> datasets;  // one file; several only for the older "datasets" form (one pool)
  std::string generator;              // or a generator (uniform, interlock, cluster, dropped, authors)
  std::vector<int> blocks;            // generator: the cube counts, drawn evenly
  double region_m = 0;                // generator: > 0 sets the centred square (uniform's "dense" scenes)
  double weight = 1;                  // share of the starts, relative to the other sources
  // a curriculum: the weight at the end of training, linear in the training progress from weight
  // (< 0: constant weight)
  double final_weight = -1;
  // the older "generator" form: seeds drawn in [0, 2^62). the "starts" form draws them in
  // [2^32, 2^62), apart from every held-out or validation seed (those are below 2^32)
  bool legacy_seeds = false;
  std::string field;  // "env.starts[2]", for messages
  double WeightAt(double progress) const {
    return final_weight < 0 ? weight : weight + (final_weight - weight) * progress;
  }
};

struct PushEnvConfig {
  // the start scenes, in every form: the older "datasets" (one source, every file one pool) and
  // "generator" + "blocks" (one source) are read into it too
  std::vector<StartSource> starts;
  // the older forms as written (empty with "starts"): json lines of unsolvable start scenes
  // (pushtamp dataset), or, instead, start scenes made at each reset by this generator
  // ("uniform", "interlock", "cluster", "dropped" or "authors") from a seed the env's generator draws
  std::vector<std::string> datasets;
  std::string generator;
  int blocks = 5;  // cubes per generated scene
  RewardConfig reward;
  int max_pushes = 10;
  // a start scene is solved first and skipped when the solver solves it (paper fig. 4): the
  // dataset may have been made by another solver version
  bool skip_solvable_starts = true;
  std::string push_config, motion_config, camera_config, tamp_config;  // "" = assets/config defaults
};

// the start sources of a config: its starts, or the one source its older fields (datasets, or
// generator + blocks) describe (configs made in code may set only those)
std::vector<StartSource> EffectiveStarts(const PushEnvConfig& config);

// reads the env block of a training config (the fields above, plus "name"); errors name source
PushEnvConfig ParsePushEnvConfig(const nlohmann::json& params, const std::string& source);

}  // namespace pushtamp::pusher
