// the ppo update, checkpoints and weight exports, forwarded to the torch plugin; torch-free
#include "engine/rl/ppo.h"

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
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
  PolicyConfig config;
  ObsSpec obs;
  ActionSpec actions;
  try {
    const nlohmann::json a = nlohmann::json::parse(architecture);
    config.type = a.at("type").get<std::string>();
    config.activation = a.at("activation").get<std::string>();
    obs.shape = a.at("obs_shape").get<std::vector<int64_t>>();
    actions.nvec = a.at("nvec").get<std::vector<int>>();
    if (config.type == "mlp") {
      config.mlp_hidden = a.at("mlp_hidden").get<std::vector<int>>();
      config.shared_trunk = a.at("shared_trunk").get<bool>();
    } else {
      config.convs.clear();
      for (const auto& c : a.at("convs")) {
        config.convs.push_back({c.at("out_channels").get<int>(), c.at("kernel").get<int>(), c.at("stride").get<int>()});
      }
      config.cnn_hidden = a.at("cnn_hidden").get<int>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw FileError(path.string(), std::string("the exported architecture is not readable: ") + e.what());
  }
  auto policy = std::make_unique<Policy>(config, obs, actions, 0);
  ImportPolicyWeights(*policy, path);
  return policy;
}

}  // namespace pushtamp::rl
