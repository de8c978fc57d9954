#pragma once

// the libtorch half of engine/rl: the networks, the ppo update, checkpoints and exports live in
// a plugin (libpushtamp_rl_torch.so, engine/rl/torch/) that is loaded the first time a policy is
// made or read. programs and commands that never touch a network then do not load libtorch and
// its ~280 shared libraries at start-up (docs/rl.md, "the torch plugin").
#include <cstdint>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "engine/rl/config.h"
#include "engine/rl/env.h"

namespace pushtamp::rl {

class Policy;
struct RolloutBuffer;
struct UpdateStats;
struct NamedTensor;
struct PolicyOutputs;

namespace internal {

// a network and an optimiser as the plugin holds them (torch types stay behind these)
struct PolicyImpl {
  virtual ~PolicyImpl() = default;
};
struct UpdaterImpl {
  virtual ~UpdaterImpl() = default;
};

// what the plugin provides; the torch-free side (policy.cpp, ppo.cpp) forwards to it
class TorchBackend {
 public:
  virtual ~TorchBackend() = default;

  // the policy network (engine/rl/policy.h documents each)
  virtual std::unique_ptr<PolicyImpl> MakePolicy(const PolicyConfig& config, const ObsSpec& obs,
                                                 const ActionSpec& actions, uint64_t seed) const = 0;
  virtual void Act(const Policy& policy, const float* obs, const uint8_t* masks, int n, std::mt19937_64& rng,
                   bool greedy, int* actions, float* logprobs, float* values) const = 0;
  virtual void Values(const Policy& policy, const float* obs, int n, float* values) const = 0;
  virtual std::vector<float> Probabilities(const Policy& policy, const float* obs, const uint8_t* mask) const = 0;
  virtual PolicyOutputs Forward(const Policy& policy, const float* obs, int n) const = 0;
  virtual int64_t NumParameters(const Policy& policy) const = 0;
  virtual std::vector<float> FlatParameters(const Policy& policy) const = 0;
  virtual void SetFlatParameters(Policy& policy, const std::vector<float>& values) const = 0;
  virtual void SetThreads(int n) const = 0;

  // the ppo update and its checkpoints (engine/rl/ppo.h)
  virtual std::unique_ptr<UpdaterImpl> MakeUpdater(Policy& policy, const PpoConfig& config) const = 0;
  virtual UpdateStats Update(Policy& policy, const PpoConfig& config, UpdaterImpl& updater,
                             const RolloutBuffer& buffer, int64_t index, int64_t num_updates,
                             std::mt19937_64& rng) const = 0;
  virtual void SaveCheckpoint(const Policy& policy, const UpdaterImpl& updater, const std::filesystem::path& path,
                              const std::string& fingerprint, const std::string& state) const = 0;
  virtual std::string LoadCheckpoint(Policy& policy, UpdaterImpl& updater, const std::filesystem::path& path,
                                     const std::string& fingerprint) const = 0;

  // torchscript weight archives (exports)
  virtual void ExportWeights(const Policy& policy, const std::string& architecture,
                             const std::filesystem::path& path) const = 0;
  virtual std::vector<NamedTensor> LoadExportedWeights(const std::filesystem::path& path,
                                                       std::string* architecture) const = 0;
  virtual void CopyWeights(Policy& policy, const std::vector<NamedTensor>& tensors,
                           const std::filesystem::path& path) const = 0;
  // an export's own torchscript forward, run by torch's interpreter (engine/rl/ppo.h)
  virtual PolicyOutputs RunExportedForward(const std::filesystem::path& path, const float* obs, int n,
                                           int64_t obs_size) const = 0;
};

// the plugin, loaded on first call (thread-safe). throws pushtamp::Error naming the file when it
// is missing or cannot be loaded. PUSHTAMP_RL_TORCH_PLUGIN overrides where it is looked for.
const TorchBackend& Torch();
// whether the plugin is loaded in this process (for tests and start-up measurements)
bool TorchLoaded();
// where Torch() looks for the plugin
std::filesystem::path TorchPluginPath();

}  // namespace internal
}  // namespace pushtamp::rl

// the plugin's one exported symbol
extern "C" const pushtamp::rl::internal::TorchBackend* pushtamp_rl_torch_backend();
