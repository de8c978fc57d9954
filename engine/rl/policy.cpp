// the policy network, forwarded to the torch plugin (engine/rl/torch/); torch-free
#include "engine/rl/policy.h"

#include <nlohmann/json.hpp>

#include "engine/rl/internal/torch_backend.h"

namespace pushtamp::rl {

Policy::Policy(const PolicyConfig& config, const ObsSpec& obs, const ActionSpec& actions, uint64_t seed)
    : config_(config), obs_(obs), actions_(actions), impl_(internal::Torch().MakePolicy(config, obs, actions, seed)) {}

Policy::~Policy() = default;

void Policy::act(const float* obs, const uint8_t* masks, int n, std::mt19937_64& rng, bool greedy, int* actions,
                 float* logprobs, float* values) const {
  internal::Torch().Act(*this, obs, masks, n, rng, greedy, actions, logprobs, values);
}

void Policy::values(const float* obs, int n, float* values) const { internal::Torch().Values(*this, obs, n, values); }

std::vector<float> Policy::probabilities(const float* obs, const uint8_t* mask) const {
  return internal::Torch().Probabilities(*this, obs, mask);
}

PolicyOutputs Policy::forward(const float* obs, int n) const { return internal::Torch().Forward(*this, obs, n); }

int64_t Policy::num_parameters() const { return internal::Torch().NumParameters(*this); }

std::vector<float> Policy::flat_parameters() const { return internal::Torch().FlatParameters(*this); }

void Policy::set_flat_parameters(const std::vector<float>& values) { internal::Torch().SetFlatParameters(*this, values); }

std::string Policy::describe() const {
  nlohmann::json j;
  j["type"] = config_.type;
  j["activation"] = config_.activation;
  j["obs_shape"] = obs_.shape;
  j["nvec"] = actions_.nvec;
  if (config_.type == "mlp") {
    j["mlp_hidden"] = config_.mlp_hidden;
    j["shared_trunk"] = config_.shared_trunk;
  } else {
    for (const ConvSpec& c : config_.convs) {
      j["convs"].push_back({{"out_channels", c.out_channels}, {"kernel", c.kernel}, {"stride", c.stride}});
    }
    j["cnn_hidden"] = config_.cnn_hidden;
  }
  return j.dump();
}

}  // namespace pushtamp::rl
