#pragma once

// the text a checkpoint and an exported policy carry beside their tensors, read and checked
// without libtorch: the trainer's state (checkpoint.pt's "state") and the network's architecture
// (policy.pt's "architecture"). libtorch reads the archives themselves (engine/rl/torch/); what
// they hold reaches the trainer and the policy only through these checks (fuzzed, tests/fuzz).
#include <cstdint>
#include <string>
#include <vector>

#include "engine/rl/config.h"
#include "engine/rl/env.h"
#include "engine/rl/vec_env.h"

namespace pushtamp::rl {

// an mpi rank's own part of a run: its generator and its environments
struct RankState {
  std::string rng, envs;
};

struct TrainerState {
  std::string rng;  // the trainer's std::mt19937_64, as operator<< wrote it
  int64_t update = 0, global_step = 0, solved_step = -1;
  std::string envs;  // VecEnv::save_state()
  std::vector<EpisodeInfo> window;
  std::vector<RankState> ranks;  // a run over mpi: ranks 1.. (rank 0's are rng and envs above)
};

// a rank's state as json text ({"rng", "envs"}), and back (throws Error saying what is wrong)
std::string RankStateText(const RankState& state);
RankState ParseRankState(const std::string& text);

// throws pushtamp::Error saying what is wrong (the caller adds the file)
TrainerState ParseTrainerState(const std::string& text);

// the network an exported policy was made for (Policy::describe()), its sizes bounded so that a
// corrupt file cannot ask for a network that does not fit in memory
struct PolicyArchitecture {
  PolicyConfig config;
  ObsSpec obs;
  ActionSpec actions;
};

// throws pushtamp::Error saying what is wrong (the caller adds the file)
PolicyArchitecture ParseArchitecture(const std::string& text);

}  // namespace pushtamp::rl
