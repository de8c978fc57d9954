#pragma once

// what an mpi rank sends the learner (rank 0) after its rollout: the transitions with their
// advantages, the episodes it finished and its own state (generator, environments) for the
// checkpoint, as one byte string; and the learner's joined batch of every rank's transitions
#include <string>
#include <vector>

#include "engine/rl/rollout.h"
#include "engine/rl/vec_env.h"

namespace pushtamp::rl {

struct RankRollout {
  RolloutBuffer buffer;
  std::vector<EpisodeInfo> episodes;
  std::string state;  // the rank's generator and environments, as the checkpoint holds them
};

std::string PackRankRollout(const RolloutBuffer& buffer, const std::vector<EpisodeInfo>& episodes,
                            const std::string& state);
// throws Error when the bytes are not a packed rollout
RankRollout UnpackRankRollout(const std::string& bytes);

// one buffer of every rank's transitions, as one vector of environments: rank r's environment e
// is environment r * num_envs + e (time-major, as RolloutBuffer). the buffers must share their shape
RolloutBuffer JoinRollouts(const std::vector<const RolloutBuffer*>& buffers);

// floats as bytes and back (the parameters rank 0 broadcasts)
std::string PackFloats(const std::vector<float>& values);
std::vector<float> UnpackFloats(const std::string& bytes);

}  // namespace pushtamp::rl
