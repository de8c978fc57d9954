// the ppo update, checkpoints and weight exports, forwarded to the torch plugin; torch-free
#include "engine/rl/ppo.h"

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/rl/checkpoint_state.h"
#include "engine/rl/internal/torch_backend.h"

namespace pushtamp::rl {

PpoUpdater::PpoUpdater(Policy& policy, const PpoConfig& config)
    : policy_(policy), config_(config), impl_(internal::Torch().MakeUpdater(policy, config)) {}

PpoUpdater::~PpoUpdater() = default;

UpdateStats PpoUpdater::update(const RolloutBuffer& buffer, int64_t index, int64_t num_updates, std::mt19937_64& rng) {
  return internal::Torch().Update(policy_, config_, *impl_, buffer, index, num_updates, rng);
}

void PpoUpdater::save_checkpoint(const std::filesystem::path& path, const std::string& fingerprint,
                                 const std::string& state) const {
  internal::Torch().SaveCheckpoint(policy_, *impl_, path, fingerprint, state);
}

std::string PpoUpdater::load_checkpoint(const std::filesystem::path& path, const std::string& fingerprint) {
  return internal::Torch().LoadCheckpoint(policy_, *impl_, path, fingerprint);
}

void ExportPolicyWeights(const Policy& policy, const std::filesystem::path& path) {
  internal::Torch().ExportWeights(policy, policy.describe(), path);
}

std::vector<NamedTensor> LoadExportedWeights(const std::filesystem::path& path, std::string* architecture) {
  return internal::Torch().LoadExportedWeights(path, architecture);
}

PolicyOutputs RunExportedForward(const std::filesystem::path& path, const float* obs, int n, int64_t obs_size) {
  return internal::Torch().RunExportedForward(path, obs, n, obs_size);
}

void ImportPolicyWeights(Policy& policy, const std::filesystem::path& path) {
  std::string architecture;
  const std::vector<NamedTensor> tensors = LoadExportedWeights(path, &architecture);
  if (architecture != policy.describe()) {
    throw FileError(path.string(), "weights are for " + architecture + ", this policy is " + policy.describe());
  }
  internal::Torch().CopyWeights(policy, tensors, path);
}

std::unique_ptr<Policy> LoadExportedPolicy(const std::filesystem::path& path) {
  std::string architecture;
  LoadExportedWeights(path, &architecture);
  PolicyArchitecture a;
  try {
    a = ParseArchitecture(architecture);
  } catch (const Error& e) {
    throw FileError(path.string(), std::string("the exported architecture is not readable: ") + e.what());
  }
  auto policy = std::make_unique<Policy>(a.config, a.obs, a.actions, 0);
  ImportPolicyWeights(*policy, path);
  return policy;
}

}  // namespace pushtamp::rl
