#pragma once

// libtorch side of the policy; included only by policy.cpp and ppo.cpp
#include <torch/torch.h>

#include "engine/rl/config.h"
#include "engine/rl/env.h"

namespace pushtamp::rl::internal {

// parameter names (trunk.*, critic_trunk.*, pi.<d>.*, v.*) are part of the export format:
// see docs/rl.md before renaming anything
struct ActorCriticImpl : torch::nn::Module {
  ActorCriticImpl(const PolicyConfig& config, const ObsSpec& obs, const ActionSpec& actions);

  // logits [B, mask size] (heads concatenated) and values [B]; x is [B, obs size] flat
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& x);
  torch::Tensor value(const torch::Tensor& x);

  ObsSpec obs;
  ActionSpec actions;
  bool shared = true;
  torch::nn::Sequential trunk{nullptr};
  torch::nn::Sequential critic_trunk{nullptr};
  torch::nn::ModuleList pi{nullptr};
  torch::nn::Linear v{nullptr};

 private:
  torch::Tensor shape_input(const torch::Tensor& x) const;
};
TORCH_MODULE(ActorCritic);

struct PolicyImpl {
  ActorCritic net{nullptr};
};

// log-probabilities of `actions` [B, dims] (int64), total entropy, under (optionally masked) logits
struct Evaluation {
  torch::Tensor logprob;  // [B]
  torch::Tensor entropy;  // [B]
};
Evaluation EvaluateActions(const torch::Tensor& logits, const ActionSpec& spec, const torch::Tensor& actions,
                           const torch::Tensor& masks);

// logits with disallowed choices pushed to a large negative number (masks: uint8 [B, mask size] or undefined)
torch::Tensor ApplyMask(const torch::Tensor& logits, const torch::Tensor& masks);

}  // namespace pushtamp::rl::internal
