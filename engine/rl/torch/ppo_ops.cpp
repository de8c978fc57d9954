// the ppo update, checkpoints and torchscript weight archives, as the backend gives them to
// engine/rl/ppo.cpp
#include "engine/rl/ppo.h"

#include <algorithm>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include <torch/script.h>

#include "engine/common/error.h"
#include "engine/rl/torch/actor_critic.h"
#include "engine/rl/torch/script_export.h"

namespace pushtamp::rl::internal {

namespace {

constexpr const char* kCheckpointFormat = "pushtamp-rl-checkpoint-1";

torch::Tensor Floats(const std::vector<float>& v, int64_t rows, int64_t cols) {
  return torch::from_blob(const_cast<float*>(v.data()), {rows, cols}, torch::kFloat32);
}

std::string FirstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

void RenameOver(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw FileError(path.string(), "cannot replace file: " + ec.message());
  }
}

}  // namespace

std::unique_ptr<UpdaterImpl> TorchBackendImpl::MakeUpdater(Policy& policy, const PpoConfig& config) const {
  return std::make_unique<TorchUpdater>(Net(policy), config);
}

UpdateStats TorchBackendImpl::Update(Policy& policy, const PpoConfig& c, UpdaterImpl& updater, const RolloutBuffer& b,
                                     int64_t index, int64_t num_updates, std::mt19937_64& rng) const {
  ActorCritic& net = Net(policy);
  TorchUpdater* impl_ = &static_cast<TorchUpdater&>(updater);
  const ActionSpec& spec = policy.action_spec();
  const int64_t batch = b.size();
  const int64_t minibatch = batch / c.num_minibatches;

  UpdateStats stats;
  const double frac = c.anneal_lr || c.anneal_clip
                          ? 1.0 - static_cast<double>(index) / static_cast<double>(std::max<int64_t>(num_updates, 1))
                          : 1.0;
  stats.learning_rate = c.anneal_lr ? frac * c.learning_rate : c.learning_rate;
  stats.clip_coef = c.anneal_clip ? frac * c.clip_coef : c.clip_coef;
  for (auto& group : impl_->optimizer.param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(stats.learning_rate);
  }

  const torch::Tensor obs = Floats(b.obs, batch, b.obs_size);
  const torch::Tensor actions =
      torch::from_blob(const_cast<int64_t*>(b.actions.data()), {batch, b.action_dims}, torch::kInt64);
  torch::Tensor masks;
  if (b.mask_size > 0) {
    masks = torch::from_blob(const_cast<uint8_t*>(b.masks.data()), {batch, b.mask_size}, torch::kUInt8);
  }
  const torch::Tensor old_logp = Floats(b.logprobs, batch, 1).squeeze(1);
  const torch::Tensor old_values = Floats(b.values, batch, 1).squeeze(1);
  const torch::Tensor advantages = Floats(b.advantages, batch, 1).squeeze(1);
  const torch::Tensor returns = Floats(b.returns, batch, 1).squeeze(1);
  const double clip = stats.clip_coef;

  std::vector<int64_t> order(static_cast<size_t>(batch));
  int samples = 0;
  for (int epoch = 0; epoch < c.update_epochs; ++epoch) {
    // fisher-yates with our generator, so the shuffle is part of the checkpointed state
    std::iota(order.begin(), order.end(), 0);
    for (int64_t i = batch - 1; i > 0; --i) {
      std::uniform_int_distribution<int64_t> pick(0, i);
      std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(pick(rng))]);
    }
    const torch::Tensor perm = torch::from_blob(order.data(), {batch}, torch::kInt64);
    double epoch_kl = 0.0;
    for (int64_t start = 0; start < batch; start += minibatch) {
      const torch::Tensor idx = perm.narrow(0, start, minibatch);
      const torch::Tensor mb_masks = masks.defined() ? masks.index_select(0, idx) : torch::Tensor();
      auto [logits, value] = net->forward(obs.index_select(0, idx));
      const Evaluation ev =
          EvaluateActions(logits, spec, actions.index_select(0, idx), mb_masks);
      const torch::Tensor log_ratio = ev.logprob - old_logp.index_select(0, idx);
      const torch::Tensor ratio = log_ratio.exp();
      double approx_kl = 0.0, clip_fraction = 0.0;
      {
        torch::NoGradGuard no_grad;
        approx_kl = ((ratio - 1) - log_ratio).mean().item<double>();
        clip_fraction = ((ratio - 1.0).abs() > clip).to(torch::kFloat32).mean().item<double>();
      }
      torch::Tensor adv = advantages.index_select(0, idx);
      if (c.norm_adv) adv = (adv - adv.mean()) / (adv.std() + 1e-8);
      const torch::Tensor pg_loss = torch::max(-adv * ratio, -adv * torch::clamp(ratio, 1.0 - clip, 1.0 + clip)).mean();
      const torch::Tensor ret = returns.index_select(0, idx);
      torch::Tensor v_loss;
      if (c.clip_vloss) {
        const torch::Tensor old_v = old_values.index_select(0, idx);
        const torch::Tensor clipped = old_v + torch::clamp(value - old_v, -clip, clip);
        v_loss = 0.5 * torch::max((value - ret).pow(2), (clipped - ret).pow(2)).mean();
      } else {
        v_loss = 0.5 * (value - ret).pow(2).mean();
      }
      const torch::Tensor entropy = ev.entropy.mean();
      const torch::Tensor loss = pg_loss - c.ent_coef * entropy + c.vf_coef * v_loss;
      impl_->optimizer.zero_grad();
      loss.backward();
      torch::nn::utils::clip_grad_norm_(net->parameters(), c.max_grad_norm);
      impl_->optimizer.step();

      stats.policy_loss += pg_loss.item<double>();
      stats.value_loss += v_loss.item<double>();
      stats.entropy += entropy.item<double>();
      stats.approx_kl += approx_kl;
      stats.clip_fraction += clip_fraction;
      epoch_kl += approx_kl;
      ++samples;
    }
    stats.epochs = epoch + 1;
    if (c.target_kl > 0.0 && epoch_kl / static_cast<double>(c.num_minibatches) > c.target_kl) break;
  }
  const double n = std::max(samples, 1);
  stats.policy_loss /= n;
  stats.value_loss /= n;
  stats.entropy /= n;
  stats.approx_kl /= n;
  stats.clip_fraction /= n;
  {
    const double var_ret = returns.var().item<double>();
    stats.explained_variance = var_ret == 0.0 ? 0.0 : 1.0 - (returns - old_values).var().item<double>() / var_ret;
  }
  return stats;
}

void TorchBackendImpl::SaveCheckpoint(const Policy& policy, const UpdaterImpl& updater,
                                      const std::filesystem::path& path, const std::string& fingerprint,
                                      const std::string& state) const {
  const auto* impl_ = &static_cast<const TorchUpdater&>(updater);
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  try {
    torch::serialize::OutputArchive archive;
    archive.write("format", c10::IValue(std::string(kCheckpointFormat)));
    archive.write("fingerprint", c10::IValue(fingerprint));
    archive.write("state", c10::IValue(state));
    torch::serialize::OutputArchive weights, optimizer;
    Net(policy)->save(weights);
    impl_->optimizer.save(optimizer);
    archive.write("policy", weights);
    archive.write("optimizer", optimizer);
    archive.save_to(tmp.string());
  } catch (const c10::Error& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw FileError(path.string(), "cannot write checkpoint: " + FirstLine(e.what()));
  }
  RenameOver(tmp, path);
}

std::string TorchBackendImpl::LoadCheckpoint(Policy& policy, UpdaterImpl& updater, const std::filesystem::path& path,
                                             const std::string& fingerprint) const {
  auto* impl_ = &static_cast<TorchUpdater&>(updater);
  if (!std::filesystem::exists(path)) throw FileError(path.string(), "checkpoint not found");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path.string());
  } catch (const std::exception& e) {
    throw FileError(path.string(), "not a readable checkpoint (corrupt, truncated, or not a torch archive): " +
                                       FirstLine(e.what()));
  }
  c10::IValue format, stored_fingerprint, state;
  if (!archive.try_read("format", format) || !format.isString() || format.toStringRef() != kCheckpointFormat) {
    throw FileError(path.string(), std::string("not a pushtamp rl checkpoint (expected format '") + kCheckpointFormat +
                                       "')");
  }
  if (!archive.try_read("fingerprint", stored_fingerprint) || !stored_fingerprint.isString() ||
      !archive.try_read("state", state) || !state.isString()) {
    throw FileError(path.string(), "checkpoint lacks its fingerprint or trainer state (corrupt?)");
  }
  if (stored_fingerprint.toStringRef() != fingerprint) {
    throw FileError(path.string(), "checkpoint does not match this run: it was made for " +
                                       stored_fingerprint.toStringRef() + ", this run is " + fingerprint);
  }
  try {
    torch::serialize::InputArchive weights, optimizer;
    archive.read("policy", weights);
    archive.read("optimizer", optimizer);
    Net(policy)->load(weights);
    impl_->optimizer.load(optimizer);
  } catch (const c10::Error& e) {
    throw FileError(path.string(), "checkpoint weights or optimiser state do not fit: " + FirstLine(e.what()));
  }
  return state.toStringRef();
}

void TorchBackendImpl::ExportWeights(const Policy& policy, const std::string& architecture,
                                     const std::filesystem::path& path) const {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  try {
    ScriptPolicy(*Net(policy), architecture).save(tmp.string());
  } catch (const c10::Error& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw FileError(path.string(), "cannot write weights: " + FirstLine(e.what()));
  }
  RenameOver(tmp, path);
}

std::vector<NamedTensor> TorchBackendImpl::LoadExportedWeights(const std::filesystem::path& path,
                                                               std::string* architecture) const {
  torch::jit::Module module;
  try {
    module = torch::jit::load(path.string());
  } catch (const std::exception& e) {
    throw FileError(path.string(), "not a torchscript archive: " + FirstLine(e.what()));
  }
  std::vector<NamedTensor> out;
  for (const auto& p : module.named_parameters(/*recurse=*/true)) {
    const torch::Tensor t = p.value.detach().contiguous().to(torch::kFloat32);
    out.push_back({p.name, t.sizes().vec(), std::vector<float>(t.data_ptr<float>(), t.data_ptr<float>() + t.numel())});
  }
  if (architecture) {
    *architecture = module.hasattr("architecture") ? module.attr("architecture").toStringRef() : std::string();
  }
  return out;
}

void TorchBackendImpl::CopyWeights(Policy& policy, const std::vector<NamedTensor>& tensors,
                                   const std::filesystem::path& path) const {
  torch::NoGradGuard no_grad;
  auto params = Net(policy)->named_parameters(/*recurse=*/true);
  auto shape = [](const std::vector<int64_t>& sizes) {
    std::string out = "[";
    for (size_t i = 0; i < sizes.size(); ++i) out += (i ? ", " : "") + std::to_string(sizes[i]);
    return out + "]";
  };
  // every parameter of the policy must come from the file with its exact shape: a missing one
  // would keep its initial weights, and a transposed one of the same size would load scrambled
  std::set<std::string> given;
  for (const NamedTensor& t : tensors) {
    const torch::Tensor* dst = params.find(t.name);
    if (!dst) throw FileError(path.string(), "parameter '" + t.name + "' is not one of this policy's");
    const std::vector<int64_t> want = dst->sizes().vec();
    if (t.shape != want) {
      throw FileError(path.string(), "parameter '" + t.name + "' has shape " + shape(t.shape) + ", this policy's is " +
                                         shape(want));
    }
    if (static_cast<int64_t>(t.values.size()) != dst->numel()) {
      throw FileError(path.string(), "parameter '" + t.name + "' has " + std::to_string(t.values.size()) +
                                         " values for shape " + shape(want));
    }
    if (!given.insert(t.name).second) throw FileError(path.string(), "parameter '" + t.name + "' is given twice");
  }
  for (const auto& p : params) {
    if (!given.count(p.key())) throw FileError(path.string(), "parameter '" + p.key() + "' is missing");
  }
  for (const NamedTensor& t : tensors) {
    torch::Tensor* dst = params.find(t.name);
    dst->copy_(torch::from_blob(const_cast<float*>(t.values.data()), dst->sizes(), torch::kFloat32));
  }
}

}  // namespace pushtamp::rl::internal

// the plugin's entry point (engine/rl/internal/torch_backend.h)
extern "C" __attribute__((visibility("default"))) const pushtamp::rl::internal::TorchBackend*
pushtamp_rl_torch_backend() {
  static const pushtamp::rl::internal::TorchBackendImpl backend;
  return &backend;
}
