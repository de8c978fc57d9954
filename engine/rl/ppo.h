#pragma once

#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "engine/rl/config.h"
#include "engine/rl/policy.h"
#include "engine/rl/rollout.h"

namespace pushtamp::rl {

struct UpdateStats {
  double policy_loss = 0.0;
  double value_loss = 0.0;
  double entropy = 0.0;
  double approx_kl = 0.0;       // mean of (ratio - 1) - log ratio, over minibatches
  double clip_fraction = 0.0;   // share of samples whose ratio left [1 - clip, 1 + clip]
  double explained_variance = 0.0;
  double learning_rate = 0.0;
  double clip_coef = 0.0;
  int epochs = 0;               // fewer than update_epochs when target_kl stopped it
};

namespace internal {
struct UpdaterImpl;
}

// the ppo update (Schulman et al. 2017) on one rollout: clipped surrogate, optionally clipped
// value loss, entropy bonus, per-minibatch advantage normalisation, global gradient-norm
// clipping, adam with a linearly annealed learning rate, shuffled minibatches over epochs.
class PpoUpdater {
 public:
  PpoUpdater(Policy& policy, const PpoConfig& config);
  ~PpoUpdater();
  PpoUpdater(const PpoUpdater&) = delete;
  PpoUpdater& operator=(const PpoUpdater&) = delete;

  // update `index` (0-based) of `num_updates`; rng shuffles the minibatches
  UpdateStats update(const RolloutBuffer& buffer, int64_t index, int64_t num_updates, std::mt19937_64& rng);

  // checkpoint: policy weights, adam state, and the caller's own state (text) under a
  // fingerprint that must match on load. written to path.tmp, then renamed over path.
  void save_checkpoint(const std::filesystem::path& path, const std::string& fingerprint,
                       const std::string& state) const;
  // loads weights and optimiser state; returns the caller's state. throws Error naming the
  // file when it is unreadable, not a checkpoint, or made for another network or task.
  std::string load_checkpoint(const std::filesystem::path& path, const std::string& fingerprint);

 private:
  Policy& policy_;
  PpoConfig config_;
  std::unique_ptr<internal::UpdaterImpl> impl_;
};

// the policy as a torchscript module (atomic write): python's torch.jit.load(path) gives a module
// whose forward(obs) returns each head's logits and the value (obs [batch, *obs_shape] floats);
// dict(m.named_parameters()) holds 'trunk.0.weight', ... and the attribute 'architecture' the
// architecture json (Policy::describe), 'format' "pushtamp-policy-torchscript-1" (docs/rl.md)
void ExportPolicyWeights(const Policy& policy, const std::filesystem::path& path);

struct NamedTensor {
  std::string name;
  std::vector<int64_t> shape;
  std::vector<float> values;
};
// reads an exported archive back through the torchscript loader (torch::jit::load, the loader
// python uses): every parameter by name, and the architecture json
std::vector<NamedTensor> LoadExportedWeights(const std::filesystem::path& path, std::string* architecture = nullptr);
// the file's own forward (torchscript, run by torch's interpreter, as python's torch.jit.load
// runs it) on n observations ([n, obs size] floats): logits [n, mask size] and values [n]. throws
// Error naming the file when it is unreadable or has no forward (exports before the scripted
// format held only the parameters; pushtamp export-policy rewrites them)
PolicyOutputs RunExportedForward(const std::filesystem::path& path, const float* obs, int n, int64_t obs_size);
// copies exported weights into a policy of the same architecture (throws Error on a mismatch)
void ImportPolicyWeights(Policy& policy, const std::filesystem::path& path);
// a policy rebuilt from an exported archive alone: the network its architecture json names,
// with its weights (throws Error naming the file when it is unreadable or not an export)
std::unique_ptr<Policy> LoadExportedPolicy(const std::filesystem::path& path);

}  // namespace pushtamp::rl
