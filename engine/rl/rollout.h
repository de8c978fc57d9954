#pragma once

#include <cstdint>
#include <vector>

namespace pushtamp::rl {

// one rollout of num_steps x num_envs transitions, time-major: index t * num_envs + env.
// dones[i] = 1 when the episode ended with transition i (terminated or truncated); a
// truncated transition's reward already holds gamma * V(final observation).
struct RolloutBuffer {
  RolloutBuffer() = default;
  RolloutBuffer(int num_steps, int num_envs, int64_t obs_size, int action_dims, int mask_size);

  int num_steps = 0;
  int num_envs = 0;
  int64_t obs_size = 0;
  int action_dims = 0;
  int mask_size = 0;  // 0 when the environment has no action mask

  std::vector<float> obs;          // [T*N, obs_size]
  std::vector<int64_t> actions;    // [T*N, action_dims]
  std::vector<uint8_t> masks;      // [T*N, mask_size]
  std::vector<float> logprobs;     // log pi_old(a|s), [T*N]
  std::vector<float> values;       // V_old(s), [T*N]
  std::vector<float> rewards;      // [T*N]
  std::vector<uint8_t> dones;      // [T*N]
  std::vector<float> advantages;   // filled by ComputeGae
  std::vector<float> returns;      // advantages + values

  int size() const { return num_steps * num_envs; }
};

// generalised advantage estimation (Schulman et al. 2016) over the buffer; last_values are
// V(s_T) for the observations after the last step
void ComputeGae(RolloutBuffer& buffer, const float* last_values, float gamma, float lambda);

}  // namespace pushtamp::rl
