#include "engine/rl/config.h"

#include <cstdint>
#include <map>
#include <mutex>
#include <set>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/rl/cartpole.h"
#include "engine/rl/gridpush.h"

namespace pushtamp::rl {

namespace {

void CheckKeys(const nlohmann::json& j, const std::string& path, const std::string& source,
               const std::set<std::string>& allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!allowed.count(it.key())) {
      throw FieldError(source, path.empty() ? it.key() : path + "." + it.key(), "unknown field");
    }
  }
}

int Int(const JsonReader& r, const std::string& key, int fallback, int min_value) {
  if (!r.Has(key)) return fallback;
  const long long v = r.Integer(key);
  if (v < min_value) throw FieldError(r.source(), r.Child(key), "must be >= " + std::to_string(min_value));
  // a larger one would wrap around in an int
  if (v > INT32_MAX) throw FieldError(r.source(), r.Child(key), "must be <= " + std::to_string(INT32_MAX));
  return static_cast<int>(v);
}

double Num(const JsonReader& r, const std::string& key, double fallback) {
  return r.Has(key) ? r.Number(key) : fallback;
}

bool Flag(const JsonReader& r, const std::string& key, bool fallback) { return r.Has(key) ? r.Bool(key) : fallback; }

PolicyConfig ParsePolicy(const nlohmann::json& j, const std::string& source) {
  CheckKeys(j, "policy", source,
            {"type", "activation", "mlp_hidden", "shared_trunk", "convs", "cnn_hidden", "hidden_gain", "policy_gain",
             "value_gain"});
  JsonReader r(j, "policy", source);
  PolicyConfig p;
  if (r.Has("type")) p.type = r.String("type");
  if (p.type != "mlp" && p.type != "cnn") throw FieldError(source, "policy.type", "expected \"mlp\" or \"cnn\"");
  if (r.Has("activation")) p.activation = r.String("activation");
  if (p.activation != "tanh" && p.activation != "relu") {
    throw FieldError(source, "policy.activation", "expected \"tanh\" or \"relu\"");
  }
  if (r.Has("mlp_hidden")) {
    p.mlp_hidden.clear();
    for (const auto& v : r.Array("mlp_hidden")) {
      if (!v.is_number_integer() || v.get<int>() < 1) {
        throw FieldError(source, "policy.mlp_hidden", "expected positive integers");
      }
      p.mlp_hidden.push_back(v.get<int>());
    }
  }
  p.shared_trunk = Flag(r, "shared_trunk", p.shared_trunk);
  if (r.Has("convs")) {
    p.convs.clear();
    const auto& convs = r.Array("convs");
    for (size_t i = 0; i < convs.size(); ++i) {
      const std::string field = "policy.convs[" + std::to_string(i) + "]";
      if (!convs[i].is_object()) throw FieldError(source, field, "expected an object");
      CheckKeys(convs[i], field, source, {"out_channels", "kernel", "stride"});
      JsonReader c(convs[i], field, source);
      p.convs.push_back({Int(c, "out_channels", 32, 1), Int(c, "kernel", 3, 1), Int(c, "stride", 1, 1)});
    }
  }
  p.cnn_hidden = Int(r, "cnn_hidden", p.cnn_hidden, 1);
  p.hidden_gain = Num(r, "hidden_gain", p.hidden_gain);
  p.policy_gain = Num(r, "policy_gain", p.policy_gain);
  p.value_gain = Num(r, "value_gain", p.value_gain);
  return p;
}

PpoConfig ParsePpo(const nlohmann::json& j, const std::string& source) {
  CheckKeys(j, "ppo", source,
            {"num_envs", "num_steps", "total_steps", "learning_rate", "anneal_lr", "anneal_clip", "adam_eps", "gamma",
             "gae_lambda", "num_minibatches", "update_epochs", "clip_coef", "clip_vloss", "vf_coef", "ent_coef",
             "max_grad_norm", "norm_adv", "target_kl"});
  JsonReader r(j, "ppo", source);
  PpoConfig p;
  p.num_envs = Int(r, "num_envs", p.num_envs, 1);
  p.num_steps = Int(r, "num_steps", p.num_steps, 1);
  if (r.Has("total_steps")) {
    const long long v = r.Integer("total_steps");
    if (v < 1) throw FieldError(source, "ppo.total_steps", "must be >= 1");
    p.total_steps = v;
  }
  p.learning_rate = r.Has("learning_rate") ? r.Positive("learning_rate") : p.learning_rate;
  p.anneal_lr = Flag(r, "anneal_lr", p.anneal_lr);
  p.anneal_clip = Flag(r, "anneal_clip", p.anneal_clip);
  p.adam_eps = r.Has("adam_eps") ? r.Positive("adam_eps") : p.adam_eps;
  p.gamma = Num(r, "gamma", p.gamma);
  p.gae_lambda = Num(r, "gae_lambda", p.gae_lambda);
  if (p.gamma < 0 || p.gamma > 1) throw FieldError(source, "ppo.gamma", "must lie in [0, 1]");
  if (p.gae_lambda < 0 || p.gae_lambda > 1) throw FieldError(source, "ppo.gae_lambda", "must lie in [0, 1]");
  p.num_minibatches = Int(r, "num_minibatches", p.num_minibatches, 1);
  p.update_epochs = Int(r, "update_epochs", p.update_epochs, 1);
  p.clip_coef = r.Has("clip_coef") ? r.Positive("clip_coef") : p.clip_coef;
  p.clip_vloss = Flag(r, "clip_vloss", p.clip_vloss);
  p.vf_coef = r.Has("vf_coef") ? r.NonNegative("vf_coef") : p.vf_coef;
  p.ent_coef = r.Has("ent_coef") ? r.NonNegative("ent_coef") : p.ent_coef;
  p.max_grad_norm = r.Has("max_grad_norm") ? r.Positive("max_grad_norm") : p.max_grad_norm;
  p.norm_adv = Flag(r, "norm_adv", p.norm_adv);
  p.target_kl = r.Has("target_kl") ? r.NonNegative("target_kl") : p.target_kl;
  if ((static_cast<int64_t>(p.num_envs) * p.num_steps) % p.num_minibatches != 0) {
    throw FieldError(source, "ppo.num_minibatches", "must divide num_envs * num_steps");
  }
  return p;
}

SolveConfig ParseSolve(const nlohmann::json& j, const std::string& source) {
  CheckKeys(j, "solve", source, {"metric", "threshold", "window", "stop_when_solved"});
  JsonReader r(j, "solve", source);
  SolveConfig s;
  if (r.Has("metric")) s.metric = r.String("metric");
  if (s.metric != "return" && s.metric != "success") {
    throw FieldError(source, "solve.metric", "expected \"return\" or \"success\"");
  }
  s.threshold = Num(r, "threshold", s.threshold);
  s.window = Int(r, "window", s.window, 1);
  s.stop_when_solved = Flag(r, "stop_when_solved", s.stop_when_solved);
  return s;
}

}  // namespace

TrainConfig ParseTrainConfig(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw FileError(source, "expected a json object");
  CheckKeys(j, "", source, {"description", "seed", "env_threads", "torch_threads", "env", "policy", "ppo", "solve"});
  JsonReader r(j, "", source);
  TrainConfig c;
  c.source = source;
  if (r.Has("seed")) {
    const long long s = r.Integer("seed");
    if (s < 0) throw FieldError(source, "seed", "must be >= 0");
    c.seed = static_cast<uint64_t>(s);
  }
  c.env_threads = Int(r, "env_threads", c.env_threads, 1);
  c.torch_threads = Int(r, "torch_threads", c.torch_threads, 1);
  if (r.Has("env")) {
    c.env_name = r.Object("env").String("name");
    c.env_params = j.at("env");
    c.env_params.erase("name");
  }
  if (r.Has("policy")) c.policy = ParsePolicy(j.at("policy"), source);
  if (r.Has("ppo")) c.ppo = ParsePpo(j.at("ppo"), source);
  if (r.Has("solve")) c.solve = ParseSolve(j.at("solve"), source);
  // validate the environment parameters now, not at the first update
  MakeEnvFactory(c.env_name, c.env_params, source)();
  return c;
}

TrainConfig LoadTrainConfig(const std::string& path) { return ParseTrainConfig(ParseJsonFile(path), path); }

namespace {

std::map<std::string, EnvMaker>& EnvMakers() {
  static std::map<std::string, EnvMaker> makers;
  return makers;
}

std::mutex& EnvMakersMutex() {
  static std::mutex m;
  return m;
}

}  // namespace

EnvFactory MakeEnvFactory(const std::string& env_name, const nlohmann::json& params, const std::string& source) {
  JsonReader r(params, "env", source);
  if (env_name == "cartpole") {
    CheckKeys(params, "env", source, {"max_steps"});
    CartPoleParams p;
    p.max_steps = Int(r, "max_steps", p.max_steps, 1);
    return [p] { return std::make_unique<CartPole>(p); };
  }
  if (env_name == "gridpush") {
    CheckKeys(params, "env", source,
              {"rows", "cols", "cell_px", "max_steps", "step_penalty", "wrong_start_penalty", "progress_reward",
               "mask_start"});
    GridPushParams p;
    p.rows = Int(r, "rows", p.rows, 2);
    p.cols = Int(r, "cols", p.cols, 2);
    p.cell_px = Int(r, "cell_px", p.cell_px, 1);
    p.max_steps = Int(r, "max_steps", p.max_steps, 1);
    p.step_penalty = static_cast<float>(Num(r, "step_penalty", p.step_penalty));
    p.wrong_start_penalty = static_cast<float>(Num(r, "wrong_start_penalty", p.wrong_start_penalty));
    p.progress_reward = static_cast<float>(Num(r, "progress_reward", p.progress_reward));
    p.mask_start = Flag(r, "mask_start", p.mask_start);
    return [p] { return std::make_unique<GridPush>(p); };
  }
  EnvMaker maker;
  std::string known = "cartpole, gridpush";
  {
    std::lock_guard<std::mutex> lock(EnvMakersMutex());
    const auto it = EnvMakers().find(env_name);
    if (it != EnvMakers().end()) maker = it->second;
    for (const auto& entry : EnvMakers()) known += ", " + entry.first;
  }
  if (maker) return maker(params, source);
  throw FieldError(source, "env.name", "unknown environment '" + env_name + "' (expected one of: " + known + ")");
}

void RegisterEnvMaker(const std::string& env_name, EnvMaker maker) {
  std::lock_guard<std::mutex> lock(EnvMakersMutex());
  EnvMakers()[env_name] = std::move(maker);
}

}  // namespace pushtamp::rl
