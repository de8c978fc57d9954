// the policy network's forward passes, as the backend gives them to engine/rl/policy.cpp
#include <dlfcn.h>

#include <algorithm>
#include <cmath>

#include "engine/rl/policy.h"
#include "engine/rl/torch/actor_critic.h"

namespace pushtamp::rl::internal {

namespace {

torch::Tensor Wrap(const float* data, int64_t rows, int64_t cols) {
  return torch::from_blob(const_cast<float*>(data), {rows, cols}, torch::kFloat32);
}

}  // namespace

std::unique_ptr<PolicyImpl> TorchBackendImpl::MakePolicy(const PolicyConfig& config, const ObsSpec& obs,
                                                         const ActionSpec& actions, uint64_t seed) const {
  torch::manual_seed(seed);
  auto impl = std::make_unique<TorchPolicy>();
  impl->net = ActorCritic(config, obs, actions);
  return impl;
}

void TorchBackendImpl::Act(const Policy& policy, const float* obs, const uint8_t* masks, int n, std::mt19937_64& rng,
                           bool greedy, int* actions, float* logprobs, float* values) const {
  const ObsSpec& obs_ = policy.obs_spec();
  const ActionSpec& actions_ = policy.action_spec();
  torch::NoGradGuard no_grad;
  auto [logits, value] = Net(policy)->forward(Wrap(obs, n, obs_.size()));
  const int64_t m = actions_.mask_size();
  torch::Tensor mask_t;
  if (masks) mask_t = torch::from_blob(const_cast<uint8_t*>(masks), {n, m}, torch::kUInt8);
  logits = ApplyMask(logits, mask_t);
  // per-dimension log-softmax, then sample on this side with our own generator
  std::vector<torch::Tensor> parts;
  int64_t offset = 0;
  for (int k : actions_.nvec) {
    parts.push_back(torch::log_softmax(logits.narrow(1, offset, k), 1));
    offset += k;
  }
  const torch::Tensor logp = torch::cat(parts, 1).contiguous();
  const float* lp = logp.data_ptr<float>();
  const float* v = value.contiguous().data_ptr<float>();
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int dims = actions_.dims();
  for (int i = 0; i < n; ++i) {
    const float* row = lp + static_cast<int64_t>(i) * m;
    double total = 0.0;
    int off = 0;
    for (int d = 0; d < dims; ++d) {
      const int k = actions_.nvec[d];
      int choice = 0;
      if (greedy) {
        for (int j = 1; j < k; ++j) {
          if (row[off + j] > row[off + choice]) choice = j;
        }
      } else {
        const double u = uniform(rng);
        double cumulative = 0.0;
        choice = -1;
        int last_allowed = 0;
        for (int j = 0; j < k; ++j) {
          const double p = std::exp(static_cast<double>(row[off + j]));
          if (p > 0.0) last_allowed = j;
          cumulative += p;
          if (u < cumulative) {
            choice = j;
            break;
          }
        }
        if (choice < 0) choice = last_allowed;  // rounding left u above the total
      }
      actions[i * dims + d] = choice;
      total += row[off + choice];
      off += k;
    }
    if (logprobs) logprobs[i] = static_cast<float>(total);
    if (values) values[i] = v[i];
  }
}

void TorchBackendImpl::Values(const Policy& policy, const float* obs, int n, float* values) const {
  const ObsSpec& obs_ = policy.obs_spec();
  torch::NoGradGuard no_grad;
  const torch::Tensor v = Net(policy)->value(Wrap(obs, n, obs_.size())).contiguous();
  std::copy(v.data_ptr<float>(), v.data_ptr<float>() + n, values);
}

std::vector<float> TorchBackendImpl::Probabilities(const Policy& policy, const float* obs, const uint8_t* mask) const {
  const ObsSpec& obs_ = policy.obs_spec();
  const ActionSpec& actions_ = policy.action_spec();
  torch::NoGradGuard no_grad;
  auto [logits, value] = Net(policy)->forward(Wrap(obs, 1, obs_.size()));
  (void)value;
  torch::Tensor mask_t;
  if (mask) mask_t = torch::from_blob(const_cast<uint8_t*>(mask), {1, actions_.mask_size()}, torch::kUInt8);
  logits = ApplyMask(logits, mask_t);
  std::vector<float> out;
  int64_t offset = 0;
  for (int k : actions_.nvec) {
    const torch::Tensor p = torch::softmax(logits.narrow(1, offset, k), 1).contiguous();
    out.insert(out.end(), p.data_ptr<float>(), p.data_ptr<float>() + k);
    offset += k;
  }
  return out;
}

PolicyOutputs TorchBackendImpl::Forward(const Policy& policy, const float* obs, int n) const {
  torch::NoGradGuard no_grad;
  auto [logits, value] = Net(policy)->forward(Wrap(obs, n, policy.obs_spec().size()));
  logits = logits.contiguous();
  value = value.contiguous();
  PolicyOutputs out;
  out.nvec = policy.action_spec().nvec;
  out.logits.assign(logits.data_ptr<float>(), logits.data_ptr<float>() + logits.numel());
  out.values.assign(value.data_ptr<float>(), value.data_ptr<float>() + value.numel());
  return out;
}

int64_t TorchBackendImpl::NumParameters(const Policy& policy) const {
  int64_t n = 0;
  for (const auto& p : Net(policy)->parameters()) n += p.numel();
  return n;
}

std::vector<float> TorchBackendImpl::FlatParameters(const Policy& policy) const {
  std::vector<float> out;
  for (const auto& p : Net(policy)->parameters()) {
    const torch::Tensor c = p.detach().contiguous();
    out.insert(out.end(), c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  }
  return out;
}

void TorchBackendImpl::SetFlatParameters(Policy& policy, const std::vector<float>& values) const {
  torch::NoGradGuard no_grad;
  int64_t total = 0;
  for (const auto& p : Net(policy)->parameters()) total += p.numel();
  if (total != static_cast<int64_t>(values.size())) {
    throw Error("policy: " + std::to_string(values.size()) + " parameter values for a network of " +
                std::to_string(total));
  }
  int64_t at = 0;
  for (auto& p : Net(policy)->parameters()) {
    const int64_t n = p.numel();
    p.copy_(torch::from_blob(const_cast<float*>(values.data()) + at, p.sizes(), torch::kFloat32));
    at += n;
  }
}

void TorchBackendImpl::SetThreads(int n) const {
  torch::set_num_threads(std::max(1, n));
  // debian's libtorch calls the system blas (libblas.so.3). where that is openblas, its own thread
  // pool would run beside torch's and oversubscribe the cores (3 vs 13 pusher steps/s measured on
  // 2 cores): give it the same count. absent (reference blas), nothing to do. the plugin is
  // loaded RTLD_LOCAL, so its blas is not in the global scope: look it up through its own handle
  using SetThreads = void (*)(int);
  void* blas = dlopen("libblas.so.3", RTLD_NOW | RTLD_NOLOAD);
  void* scope = blas ? blas : RTLD_DEFAULT;
  if (auto* set = reinterpret_cast<SetThreads>(dlsym(scope, "openblas_set_num_threads"))) set(std::max(1, n));
  if (blas) dlclose(blas);  // drops only the reference NOLOAD took
}

}  // namespace pushtamp::rl::internal
