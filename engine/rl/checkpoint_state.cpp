#include "engine/rl/checkpoint_state.h"

#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"

namespace pushtamp::rl {

namespace {

using nlohmann::json;

const json& Field(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) throw Error(std::string("missing '") + key + "'");
  return j.at(key);
}

long long Integer(const json& j, const char* key, long long lo, long long hi) {
  const json& v = Field(j, key);
  if (!v.is_number_integer()) throw Error(std::string("'") + key + "' is not an integer");
  const long long n = v.get<long long>();
  if (n < lo || n > hi) {
    throw Error(std::string("'") + key + "' = " + std::to_string(n) + " is outside " + std::to_string(lo) + ".." +
                std::to_string(hi));
  }
  return n;
}

std::string String(const json& j, const char* key) {
  const json& v = Field(j, key);
  if (!v.is_string()) throw Error(std::string("'") + key + "' is not a string");
  return v.get<std::string>();
}

// a list of whole numbers, each in lo..hi, at most max_size of them
template <class T>
std::vector<T> Integers(const json& j, const char* key, long long lo, long long hi, size_t max_size) {
  const json& v = Field(j, key);
  if (!v.is_array() || v.size() > max_size) {
    throw Error(std::string("'") + key + "' is not a list of at most " + std::to_string(max_size) + " numbers");
  }
  std::vector<T> out;
  for (const json& e : v) {
    if (!e.is_number_integer() || e.get<long long>() < lo || e.get<long long>() > hi) {
      throw Error(std::string("'") + key + "' holds an entry outside " + std::to_string(lo) + ".." + std::to_string(hi));
    }
    out.push_back(static_cast<T>(e.get<long long>()));
  }
  return out;
}

json Parse(const std::string& text, const char* what) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw Error(std::string(what) + " is not json: " + e.what());
  }
}

// networks up to a quarter of a billion weights (1 GB of floats): the pusher's has 1.7 million
constexpr double kMaxParameters = 2.5e8;

}  // namespace

TrainerState ParseTrainerState(const std::string& text) {
  const json s = Parse(text, "the trainer state");
  if (!s.is_object()) throw Error("the trainer state is not a json object");
  TrainerState t;
  t.rng = String(s, "rng");
  std::mt19937_64 rng;
  std::istringstream in(t.rng);
  in >> rng;
  if (!in) throw Error("'rng' is not a generator state");
  t.update = Integer(s, "update", 0, INT64_MAX);
  t.global_step = Integer(s, "global_step", 0, INT64_MAX);
  t.solved_step = Integer(s, "solved_step", -1, INT64_MAX);
  t.envs = String(s, "envs");
  const json& window = Field(s, "window");
  if (!window.is_array()) throw Error("'window' is not a list");
  for (const json& e : window) {
    if (!e.is_array() || e.size() != 3 || !e[0].is_number() || !e[1].is_number_integer() || !e[2].is_boolean() ||
        e[1].get<long long>() < 0 || e[1].get<long long>() > INT32_MAX) {
      throw Error("'window' holds an entry that is not [return, length >= 0, success]");
    }
    t.window.push_back({e[0].get<float>(), static_cast<int>(e[1].get<long long>()), e[2].get<bool>(), 0});
  }
  // older checkpoints and single-process runs have no other ranks
  if (s.contains("ranks")) {
    const json& ranks = s.at("ranks");
    if (!ranks.is_array() || ranks.size() > 65536) throw Error("'ranks' is not a list of at most 65536 ranks");
    for (const json& r : ranks) {
      if (!r.is_object()) throw Error("'ranks' holds an entry that is not an object");
      RankState rank{String(r, "rng"), String(r, "envs")};
      std::mt19937_64 g;
      std::istringstream rin(rank.rng);
      rin >> g;
      if (!rin) throw Error("'ranks' holds an 'rng' that is not a generator state");
      t.ranks.push_back(std::move(rank));
    }
  }
  return t;
}

std::string RankStateText(const RankState& state) { return json{{"rng", state.rng}, {"envs", state.envs}}.dump(); }

RankState ParseRankState(const std::string& text) {
  const json s = Parse(text, "the rank state");
  if (!s.is_object()) throw Error("the rank state is not a json object");
  return {String(s, "rng"), String(s, "envs")};
}

PolicyArchitecture ParseArchitecture(const std::string& text) {
  const json a = Parse(text, "the architecture");
  if (!a.is_object()) throw Error("the architecture is not a json object");
  PolicyArchitecture p;
  p.config.type = String(a, "type");
  if (p.config.type != "mlp" && p.config.type != "cnn") throw Error("'type' is not \"mlp\" or \"cnn\"");
  p.config.activation = String(a, "activation");
  if (p.config.activation != "tanh" && p.config.activation != "relu") {
    throw Error("'activation' is not \"tanh\" or \"relu\"");
  }
  p.obs.shape = Integers<int64_t>(a, "obs_shape", 1, 100000, 3);
  const size_t rank = p.obs.shape.size();
  if (rank != 1 && rank != 3) throw Error("'obs_shape' is not [n] or [channels, height, width]");
  double inputs = 1;
  for (int64_t d : p.obs.shape) inputs *= static_cast<double>(d);
  if (inputs > 1e7) throw Error("'obs_shape' asks for more than 10^7 inputs");
  p.actions.nvec = Integers<int>(a, "nvec", 1, 100000, 64);
  if (p.actions.nvec.empty()) throw Error("'nvec' is empty");
  double outputs = 1;  // the value head
  for (int k : p.actions.nvec) outputs += k;

  double parameters = 0;
  if (p.config.type == "mlp") {
    p.config.mlp_hidden = Integers<int>(a, "mlp_hidden", 1, 65536, 16);
    const json& shared = Field(a, "shared_trunk");
    if (!shared.is_boolean()) throw Error("'shared_trunk' is not true or false");
    p.config.shared_trunk = shared.get<bool>();
    double width = inputs;
    for (int h : p.config.mlp_hidden) {
      parameters += 2 * (width + 1) * h;  // actor and critic trunks
      width = h;
    }
    parameters += (width + 1) * outputs;
  } else {
    if (rank != 3) throw Error("a cnn needs 'obs_shape' [channels, height, width]");
    const json& convs = Field(a, "convs");
    if (!convs.is_array() || convs.empty() || convs.size() > 16) throw Error("'convs' is not a list of 1..16 layers");
    long long channels = p.obs.shape[0], height = p.obs.shape[1], width = p.obs.shape[2];
    p.config.convs.clear();
    for (const json& c : convs) {
      ConvSpec spec{static_cast<int>(Integer(c, "out_channels", 1, 4096)), static_cast<int>(Integer(c, "kernel", 1, 256)),
                    static_cast<int>(Integer(c, "stride", 1, 256))};
      if (spec.kernel > height || spec.kernel > width) throw Error("a conv's kernel is larger than its input");
      parameters += (static_cast<double>(channels) * spec.kernel * spec.kernel + 1) * spec.out_channels;
      height = (height - spec.kernel) / spec.stride + 1;
      width = (width - spec.kernel) / spec.stride + 1;
      channels = spec.out_channels;
      p.config.convs.push_back(spec);
    }
    p.config.cnn_hidden = static_cast<int>(Integer(a, "cnn_hidden", 1, 65536));
    parameters += (static_cast<double>(channels) * height * width + 1) * p.config.cnn_hidden;
    parameters += (p.config.cnn_hidden + 1.0) * outputs;
  }
  if (parameters > kMaxParameters) throw Error("the network would have more than 2.5 * 10^8 weights");
  return p;
}

}  // namespace pushtamp::rl
