#pragma once

// the torch plugin's own header (engine/rl/torch/): the network, and the backend it implements.
// nothing outside engine/rl/torch includes it
#include <torch/torch.h>

#include "engine/rl/config.h"
#include "engine/rl/env.h"
#include "engine/rl/internal/torch_backend.h"
#include "engine/rl/ppo.h"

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

struct TorchPolicy : PolicyImpl {
  ActorCritic net{nullptr};
};

struct TorchUpdater : UpdaterImpl {
  TorchUpdater(ActorCritic net, const PpoConfig& c)
      : optimizer(net->parameters(), torch::optim::AdamOptions(c.learning_rate).eps(c.adam_eps)) {}
  torch::optim::Adam optimizer;
};

// the network of a policy made by this plugin
ActorCritic& Net(const Policy& policy);

// log-probabilities of `actions` [B, dims] (int64), total entropy, under (optionally masked) logits
struct Evaluation {
  torch::Tensor logprob;  // [B]
  torch::Tensor entropy;  // [B]
};
Evaluation EvaluateActions(const torch::Tensor& logits, const ActionSpec& spec, const torch::Tensor& actions,
                           const torch::Tensor& masks);

// logits with disallowed choices pushed to a large negative number (masks: uint8 [B, mask size] or undefined)
torch::Tensor ApplyMask(const torch::Tensor& logits, const torch::Tensor& masks);

// the backend; its methods are defined in policy_ops.cpp, ppo_ops.cpp and script_export.cpp
class TorchBackendImpl final : public TorchBackend {
 public:
  std::unique_ptr<PolicyImpl> MakePolicy(const PolicyConfig& config, const ObsSpec& obs, const ActionSpec& actions,
                                         uint64_t seed) const override;
  void Act(const Policy& policy, const float* obs, const uint8_t* masks, int n, std::mt19937_64& rng, bool greedy,
           int* actions, float* logprobs, float* values) const override;
  void Values(const Policy& policy, const float* obs, int n, float* values) const override;
  std::vector<float> Probabilities(const Policy& policy, const float* obs, const uint8_t* mask) const override;
  PolicyOutputs Forward(const Policy& policy, const float* obs, int n) const override;
  int64_t NumParameters(const Policy& policy) const override;
  std::vector<float> FlatParameters(const Policy& policy) const override;
  void SetFlatParameters(Policy& policy, const std::vector<float>& values) const override;
  void SetThreads(int n) const override;

  std::unique_ptr<UpdaterImpl> MakeUpdater(Policy& policy, const PpoConfig& config) const override;
  UpdateStats Update(Policy& policy, const PpoConfig& config, UpdaterImpl& updater, const RolloutBuffer& buffer,
                     int64_t index, int64_t num_updates, std::mt19937_64& rng) const override;
  void SaveCheckpoint(const Policy& policy, const UpdaterImpl& updater, const std::filesystem::path& path,
                      const std::string& fingerprint, const std::string& state) const override;
  std::string LoadCheckpoint(Policy& policy, UpdaterImpl& updater, const std::filesystem::path& path,
                             const std::string& fingerprint) const override;

  void ExportWeights(const Policy& policy, const std::string& architecture,
                     const std::filesystem::path& path) const override;
  std::vector<NamedTensor> LoadExportedWeights(const std::filesystem::path& path,
                                               std::string* architecture) const override;
  void CopyWeights(Policy& policy, const std::vector<NamedTensor>& tensors,
                   const std::filesystem::path& path) const override;
  PolicyOutputs RunExportedForward(const std::filesystem::path& path, const float* obs, int n,
                                   int64_t obs_size) const override;
};

}  // namespace pushtamp::rl::internal
