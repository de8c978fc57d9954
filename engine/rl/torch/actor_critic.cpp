// the actor-critic network (architecture in docs/rl.md)
#include "engine/rl/torch/actor_critic.h"

#include "engine/common/error.h"
#include "engine/rl/policy.h"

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

// forward passes do not change a policy, but torch's modules have no const forward
ActorCritic& Net(const Policy& policy) {
  return const_cast<TorchPolicy&>(static_cast<const TorchPolicy&>(policy.impl())).net;
}

}  // namespace internal
}  // namespace pushtamp::rl
