#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/rl/env.h"

namespace pushtamp::rl {

// one convolution of the cnn trunk (no padding)
struct ConvSpec {
  int out_channels = 32;
  int kernel = 3;
  int stride = 1;
};

struct PolicyConfig {
  std::string type = "mlp";                 // "mlp" or "cnn"
  std::string activation = "tanh";          // "tanh" or "relu"
  std::vector<int> mlp_hidden = {64, 64};
  bool shared_trunk = false;                // mlp only: actor and critic share the hidden layers
  std::vector<ConvSpec> convs = {{32, 8, 4}, {64, 4, 2}, {64, 3, 1}};
  int cnn_hidden = 512;                     // width of the linear layer after the flatten
  double hidden_gain = 1.4142135623730951;  // orthogonal init gains
  double policy_gain = 0.01;
  double value_gain = 1.0;
};

struct PpoConfig {
  int num_envs = 8;
  int num_steps = 128;  // per environment per rollout
  int64_t total_steps = 200000;
  double learning_rate = 2.5e-4;
  bool anneal_lr = true;
  bool anneal_clip = false;
  double adam_eps = 1e-5;
  double gamma = 0.99;
  double gae_lambda = 0.95;
  int num_minibatches = 4;
  int update_epochs = 4;
  double clip_coef = 0.2;
  bool clip_vloss = true;
  double vf_coef = 0.5;
  double ent_coef = 0.01;
  double max_grad_norm = 0.5;
  bool norm_adv = true;       // per-minibatch advantage normalisation
  double target_kl = 0.0;     // > 0: stop an update's epochs once approx kl exceeds it
};

// the run counts as solved when the windowed metric over the last `window` finished episodes
// reaches `threshold`; metric is "return" (mean episode return) or "success" (success rate)
struct SolveConfig {
  std::string metric = "return";
  double threshold = 475.0;
  int window = 100;
  bool stop_when_solved = true;
};

struct TrainConfig {
  std::string source = "<defaults>";  // file the config came from, for error messages
  std::string env_name = "cartpole";
  nlohmann::json env_params = nlohmann::json::object();
  PolicyConfig policy;
  PpoConfig ppo;
  SolveConfig solve;
  uint64_t seed = 1;
  int env_threads = 1;
  int torch_threads = 1;
  int64_t batch_size() const { return static_cast<int64_t>(ppo.num_envs) * ppo.num_steps; }
  int64_t num_updates() const { return ppo.total_steps / batch_size(); }
};

// read a config file (see assets/config/rl/*.json); unknown or ill-typed fields name the file and field
TrainConfig LoadTrainConfig(const std::string& path);
TrainConfig ParseTrainConfig(const nlohmann::json& j, const std::string& source);

// a factory for the config's environment; throws Error for an unknown name or bad parameters
EnvFactory MakeEnvFactory(const std::string& env_name, const nlohmann::json& params, const std::string& source);

// environments defined by modules above rl (the pusher's "push") register a maker by name;
// MakeEnvFactory then knows them. the maker validates params and throws Error naming source.
using EnvMaker = std::function<EnvFactory(const nlohmann::json& params, const std::string& source)>;
void RegisterEnvMaker(const std::string& env_name, EnvMaker maker);

}  // namespace pushtamp::rl
