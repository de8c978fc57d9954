#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "engine/rl/config.h"
#include "engine/rl/env.h"

namespace pushtamp::rl {

namespace internal {
struct PolicyImpl;  // the libtorch module; see engine/rl/internal/policy_net.h
}

// the network's raw outputs for n observations: every head's logits, concatenated per
// observation ([n, mask size], head d's nvec[d] entries after those of the heads before it), and
// the state values [n]
struct PolicyOutputs {
  std::vector<int> nvec;
  std::vector<float> logits;
  std::vector<float> values;
};

// an actor-critic network: an mlp or a cnn trunk, one categorical head per action dimension and
// a value head (architecture in docs/rl.md). libtorch stays behind this pimpl.
class Policy {
 public:
  // weights are initialised orthogonally from `seed`
  Policy(const PolicyConfig& config, const ObsSpec& obs, const ActionSpec& actions, uint64_t seed);
  ~Policy();
  Policy(const Policy&) = delete;
  Policy& operator=(const Policy&) = delete;

  // for n observations ([n, obs size] floats) and optional masks ([n, mask size], 1 = allowed):
  // sample actions with rng (or take each head's most likely choice when greedy), and give
  // their log-probabilities and the state values. outputs are [n, dims], [n], [n].
  void act(const float* obs, const uint8_t* masks, int n, std::mt19937_64& rng, bool greedy, int* actions,
           float* logprobs, float* values) const;
  void values(const float* obs, int n, float* values) const;

  // per-dimension action probabilities for one observation, concatenated (mask size floats)
  std::vector<float> probabilities(const float* obs, const uint8_t* mask) const;
  // logits and values of n observations ([n, obs size] floats), unmasked
  PolicyOutputs forward(const float* obs, int n) const;

  const PolicyConfig& config() const { return config_; }
  const ObsSpec& obs_spec() const { return obs_; }
  const ActionSpec& action_spec() const { return actions_; }
  int64_t num_parameters() const;
  // every parameter, flattened in registration order (for tests and exact comparisons)
  std::vector<float> flat_parameters() const;
  // sets every parameter from flat_parameters()'s layout (the trainer's broadcast to mpi ranks);
  // throws Error when the count differs
  void set_flat_parameters(const std::vector<float>& values);
  // the architecture as json: identifies which checkpoints and exports fit this network
  std::string describe() const;

  internal::PolicyImpl& impl() { return *impl_; }
  const internal::PolicyImpl& impl() const { return *impl_; }

 private:
  PolicyConfig config_;
  ObsSpec obs_;
  ActionSpec actions_;
  std::unique_ptr<internal::PolicyImpl> impl_;
};

// libtorch intra-op threads for this process
void SetTorchThreads(int n);

}  // namespace pushtamp::rl
