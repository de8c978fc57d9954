// the policy networks: the only translation unit besides ppo.cpp that includes libtorch
#include "engine/rl/policy.h"

#include <dlfcn.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/rl/internal/policy_net.h"

namespace pushtamp::rl {

namespace internal {

namespace {

void AddActivation(torch::nn::Sequential& s, const std::string& activation) {
  if (activation == "relu") {
    s->push_back(torch::nn::ReLU());
  } else {
    s->push_back(torch::nn::Tanh());
  }
}

// the trunk from input to features; returns the feature width
int64_t BuildTrunk(torch::nn::Sequential& s, const PolicyConfig& config, const ObsSpec& obs) {
  if (config.type == "mlp") {
    int64_t in = obs.size();
    for (int h : config.mlp_hidden) {
      s->push_back(torch::nn::Linear(in, h));
      AddActivation(s, config.activation);
      in = h;
    }
    return in;
  }
  if (!obs.is_image()) throw Error("cnn policy needs an image observation {channels, height, width}");
  int64_t c = obs.shape[0], h = obs.shape[1], w = obs.shape[2];
  for (const ConvSpec& conv : config.convs) {
    s->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(c, conv.out_channels, conv.kernel).stride(conv.stride)));
    AddActivation(s, config.activation);
    c = conv.out_channels;
    h = (h - conv.kernel) / conv.stride + 1;
    w = (w - conv.kernel) / conv.stride + 1;
    if (h < 1 || w < 1) {
      throw Error("cnn policy: the convolutions shrink the " + std::to_string(obs.shape[1]) + "x" +
                  std::to_string(obs.shape[2]) + " image to nothing; use smaller kernels or strides");
    }
  }
  s->push_back(torch::nn::Flatten());
  s->push_back(torch::nn::Linear(c * h * w, config.cnn_hidden));
  AddActivation(s, config.activation);
  return config.cnn_hidden;
}

void OrthogonalInit(torch::nn::Module& m, double gain) {
  torch::NoGradGuard no_grad;
  for (auto& p : m.named_parameters(/*recurse=*/false)) {
    if (p.key() == "weight") {
      torch::nn::init::orthogonal_(p.value(), gain);
    } else if (p.key() == "bias") {
      p.value().zero_();
    }
  }
}

void InitTrunk(torch::nn::Sequential& s, double gain) {
  for (auto& child : s->children()) OrthogonalInit(*child, gain);
}

}  // namespace

ActorCriticImpl::ActorCriticImpl(const PolicyConfig& config, const ObsSpec& obs_, const ActionSpec& actions_)
    : obs(obs_), actions(actions_) {
  if (actions.dims() < 1) throw Error("policy: the action space has no dimension");
  shared = config.type == "cnn" || config.shared_trunk;
  trunk = register_module("trunk", torch::nn::Sequential());
  const int64_t features = BuildTrunk(trunk, config, obs);
  InitTrunk(trunk, config.hidden_gain);
  int64_t critic_features = features;
  if (!shared) {
    critic_trunk = register_module("critic_trunk", torch::nn::Sequential());
    critic_features = BuildTrunk(critic_trunk, config, obs);
    InitTrunk(critic_trunk, config.hidden_gain);
  }
  pi = register_module("pi", torch::nn::ModuleList());
  for (int n : actions.nvec) {
    torch::nn::Linear head(features, n);
    OrthogonalInit(*head, config.policy_gain);
    pi->push_back(head);
  }
  v = register_module("v", torch::nn::Linear(critic_features, 1));
  OrthogonalInit(*v, config.value_gain);
}

torch::Tensor ActorCriticImpl::shape_input(const torch::Tensor& x) const {
  if (obs.is_image()) return x.reshape({x.size(0), obs.shape[0], obs.shape[1], obs.shape[2]});
  return x.reshape({x.size(0), obs.size()});
}

std::pair<torch::Tensor, torch::Tensor> ActorCriticImpl::forward(const torch::Tensor& x_flat) {
  const torch::Tensor x = shape_input(x_flat);
  const torch::Tensor features = trunk->forward(x);
  std::vector<torch::Tensor> logits;
  for (const auto& head : *pi) logits.push_back(head->as<torch::nn::Linear>()->forward(features));
  const torch::Tensor critic_features = shared ? features : critic_trunk->forward(x);
  return {torch::cat(logits, 1), v->forward(critic_features).squeeze(1)};
}

torch::Tensor ActorCriticImpl::value(const torch::Tensor& x_flat) {
  const torch::Tensor x = shape_input(x_flat);
  return v->forward(shared ? trunk->forward(x) : critic_trunk->forward(x)).squeeze(1);
}

torch::Tensor ApplyMask(const torch::Tensor& logits, const torch::Tensor& masks) {
  if (!masks.defined()) return logits;
  return logits.masked_fill(masks.logical_not(), -1e8);
}

Evaluation EvaluateActions(const torch::Tensor& logits, const ActionSpec& spec, const torch::Tensor& actions,
                           const torch::Tensor& masks) {
  const torch::Tensor masked = ApplyMask(logits, masks);
  torch::Tensor logprob, entropy;
  int64_t offset = 0;
  for (int d = 0; d < spec.dims(); ++d) {
    const int64_t n = spec.nvec[d];
    const torch::Tensor lp = torch::log_softmax(masked.narrow(1, offset, n), 1);
    const torch::Tensor chosen = lp.gather(1, actions.narrow(1, d, 1)).squeeze(1);
    const torch::Tensor ent = -(lp.exp() * lp).sum(1);
    logprob = d == 0 ? chosen : logprob + chosen;
    entropy = d == 0 ? ent : entropy + ent;
    offset += n;
  }
  return {logprob, entropy};
}

}  // namespace internal

namespace {

torch::Tensor Wrap(const float* data, int64_t rows, int64_t cols) {
  return torch::from_blob(const_cast<float*>(data), {rows, cols}, torch::kFloat32);
}

}  // namespace

Policy::Policy(const PolicyConfig& config, const ObsSpec& obs, const ActionSpec& actions, uint64_t seed)
    : config_(config), obs_(obs), actions_(actions), impl_(std::make_unique<internal::PolicyImpl>()) {
  torch::manual_seed(seed);
  impl_->net = internal::ActorCritic(config, obs, actions);
}

Policy::~Policy() = default;

void Policy::act(const float* obs, const uint8_t* masks, int n, std::mt19937_64& rng, bool greedy, int* actions,
                 float* logprobs, float* values) const {
  torch::NoGradGuard no_grad;
  auto [logits, value] = impl_->net->forward(Wrap(obs, n, obs_.size()));
  const int64_t m = actions_.mask_size();
  torch::Tensor mask_t;
  if (masks) mask_t = torch::from_blob(const_cast<uint8_t*>(masks), {n, m}, torch::kUInt8);
  logits = internal::ApplyMask(logits, mask_t);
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

void Policy::values(const float* obs, int n, float* values) const {
  torch::NoGradGuard no_grad;
  const torch::Tensor v = impl_->net->value(Wrap(obs, n, obs_.size())).contiguous();
  std::copy(v.data_ptr<float>(), v.data_ptr<float>() + n, values);
}

std::vector<float> Policy::probabilities(const float* obs, const uint8_t* mask) const {
  torch::NoGradGuard no_grad;
  auto [logits, value] = impl_->net->forward(Wrap(obs, 1, obs_.size()));
  (void)value;
  torch::Tensor mask_t;
  if (mask) mask_t = torch::from_blob(const_cast<uint8_t*>(mask), {1, actions_.mask_size()}, torch::kUInt8);
  logits = internal::ApplyMask(logits, mask_t);
  std::vector<float> out;
  int64_t offset = 0;
  for (int k : actions_.nvec) {
    const torch::Tensor p = torch::softmax(logits.narrow(1, offset, k), 1).contiguous();
    out.insert(out.end(), p.data_ptr<float>(), p.data_ptr<float>() + k);
    offset += k;
  }
  return out;
}

int64_t Policy::num_parameters() const {
  int64_t n = 0;
  for (const auto& p : impl_->net->parameters()) n += p.numel();
  return n;
}

std::vector<float> Policy::flat_parameters() const {
  std::vector<float> out;
  for (const auto& p : impl_->net->parameters()) {
    const torch::Tensor c = p.detach().contiguous();
    out.insert(out.end(), c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  }
  return out;
}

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

void SetTorchThreads(int n) {
  torch::set_num_threads(std::max(1, n));
  // debian's libtorch calls the system blas (libblas.so.3). where that is openblas, its own thread
  // pool would run beside torch's and oversubscribe the cores (3 vs 13 pusher steps/s measured on
  // 2 cores): give it the same count. absent (reference blas), nothing to do.
  using SetThreads = void (*)(int);
  if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(std::max(1, n));
}

}  // namespace pushtamp::rl
