#include "engine/rl/rollout.h"

#include <cstddef>

using std::size_t;

namespace pushtamp::rl {

RolloutBuffer::RolloutBuffer(int num_steps_, int num_envs_, int64_t obs_size_, int action_dims_, int mask_size_)
    : num_steps(num_steps_), num_envs(num_envs_), obs_size(obs_size_), action_dims(action_dims_), mask_size(mask_size_) {
  const auto n = static_cast<size_t>(num_steps) * static_cast<size_t>(num_envs);
  obs.assign(n * static_cast<size_t>(obs_size), 0.0F);
  actions.assign(n * static_cast<size_t>(action_dims), 0);
  masks.assign(n * static_cast<size_t>(mask_size), 1);
  logprobs.assign(n, 0.0F);
  values.assign(n, 0.0F);
  rewards.assign(n, 0.0F);
  dones.assign(n, 0);
  advantages.assign(n, 0.0F);
  returns.assign(n, 0.0F);
}

void ComputeGae(RolloutBuffer& b, const float* last_values, float gamma, float lambda) {
  const int n = b.num_envs;
  for (int e = 0; e < n; ++e) {
    float last_gae = 0.0F;
    for (int t = b.num_steps - 1; t >= 0; --t) {
      const int i = t * n + e;
      const float next_nonterminal = b.dones[i] ? 0.0F : 1.0F;
      const float next_value = t == b.num_steps - 1 ? last_values[e] : b.values[i + n];
      const float delta = b.rewards[i] + gamma * next_value * next_nonterminal - b.values[i];
      last_gae = delta + gamma * lambda * next_nonterminal * last_gae;
      b.advantages[i] = last_gae;
      b.returns[i] = last_gae + b.values[i];
    }
  }
}

}  // namespace pushtamp::rl
