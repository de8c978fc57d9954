#include "engine/pusher/push_env_config.h"

#include <filesystem>
#include <set>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::pusher {

namespace {

const std::set<std::string>& Generators() {
  static const std::set<std::string> g = {"uniform", "interlock", "cluster", "dropped", "authors"};
  return g;
}

std::string CheckedGenerator(const JsonReader& r, const std::string& key) {
  const std::string g = r.String(key);
  if (!Generators().count(g)) {
    throw FieldError(r.source(), r.Child(key),
                     "unknown generator '" + g + "' (expected uniform, interlock, cluster, dropped or authors)");
  }
  return g;
}

int CheckedBlocks(const nlohmann::json& v, const std::string& source, const std::string& field) {
  if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 64) {
    throw FieldError(source, field, "expected a cube count 1..64");
  }
  return static_cast<int>(v.get<long long>());
}

// relative paths are relative to the config file
std::string DatasetPath(const nlohmann::json& v, const std::string& source, const std::string& field) {
  if (!v.is_string()) throw FieldError(source, field, "expected a path");
  std::filesystem::path p = v.get<std::string>();
  if (p.is_relative()) p = std::filesystem::path(source).parent_path() / p;
  return p.lexically_normal().string();
}

// one entry of "starts": {"dataset": path} or {"generator": name, "blocks": n or [n, ...],
// "region_m": side}, each with "weight" and optionally "final_weight" (a curriculum)
StartSource ParseStart(const nlohmann::json& e, const std::string& source, const std::string& field) {
  if (!e.is_object()) throw FieldError(source, field, "expected an object");
  const std::set<std::string> allowed = {"dataset", "generator", "blocks", "region_m", "weight", "final_weight"};
  for (auto it = e.begin(); it != e.end(); ++it) {
    if (!allowed.count(it.key())) throw FieldError(source, field + "." + it.key(), "unknown field");
  }
  const JsonReader r(e, field, source);
  StartSource s;
  s.field = field;
  if (r.Has("dataset") == r.Has("generator")) {
    throw FieldError(source, field, "give a dataset or a generator (one of the two)");
  }
  if (r.Has("dataset")) {
    s.datasets.push_back(DatasetPath(r.Get("dataset"), source, r.Child("dataset")));
    for (const char* k : {"blocks", "region_m"}) {
      if (r.Has(k)) throw FieldError(source, r.Child(k), "only with a generator (a dataset's scenes are made)");
    }
  } else {
    s.generator = CheckedGenerator(r, "generator");
    if (!r.Has("blocks")) throw FieldError(source, r.Child("blocks"), "missing (a count or a list of counts)");
    const nlohmann::json& b = r.Get("blocks");
    if (b.is_array()) {
      if (b.empty()) throw FieldError(source, r.Child("blocks"), "needs at least one count");
      for (size_t i = 0; i < b.size(); ++i) {
        s.blocks.push_back(CheckedBlocks(b[i], source, r.Child("blocks") + "[" + std::to_string(i) + "]"));
      }
    } else {
      s.blocks.push_back(CheckedBlocks(b, source, r.Child("blocks")));
    }
    if (r.Has("region_m")) {
      if (s.generator != "uniform") throw FieldError(source, r.Child("region_m"), "only for the uniform generator");
      s.region_m = r.Positive("region_m");
    }
  }
  if (!r.Has("weight")) throw FieldError(source, r.Child("weight"), "missing (the source's share of the starts)");
  s.weight = r.NonNegative("weight");
  if (r.Has("final_weight")) s.final_weight = r.NonNegative("final_weight");
  return s;
}

std::vector<StartSource> ParseStarts(const JsonReader& r, const std::string& source) {
  const nlohmann::json& starts = r.Array("starts");
  if (starts.empty()) throw FieldError(source, "env.starts", "needs at least one source");
  std::vector<StartSource> out;
  double first = 0, last = 0;
  for (size_t i = 0; i < starts.size(); ++i) {
    out.push_back(ParseStart(starts[i], source, "env.starts[" + std::to_string(i) + "]"));
    first += out.back().WeightAt(0);
    last += out.back().WeightAt(1);
  }
  // the weights are linear in the progress, so positive sums at both ends keep every sum positive
  if (!(first > 0) || !(last > 0)) {
    throw FieldError(source, "env.starts", "the weights sum to 0 (at the start or at the end of training)");
  }
  return out;
}

// the fields after the start scenes'
PushEnvConfig ParseRest(const JsonReader& r, const std::string& source, PushEnvConfig c) {
  if (r.Has("tau_s")) c.reward.tau_s = r.Positive("tau_s");
  if (r.Has("tau_work")) c.reward.tau_work = r.Positive("tau_work");
  if (r.Has("max_pushes")) {
    const long long n = r.Integer("max_pushes");
    if (n < 1 || n > 100000) throw FieldError(source, "env.max_pushes", "expected 1..100000");
    c.max_pushes = static_cast<int>(n);
  }
  if (r.Has("invalid_reward")) c.reward.invalid_reward = static_cast<float>(r.Number("invalid_reward"));
  if (r.Has("solved_reward")) c.reward.solved_reward = static_cast<float>(r.Number("solved_reward"));
  if (r.Has("skip_solvable_starts")) c.skip_solvable_starts = r.Bool("skip_solvable_starts");
  if (r.Has("push_config")) c.push_config = r.String("push_config");
  if (r.Has("motion_config")) c.motion_config = r.String("motion_config");
  if (r.Has("camera_config")) c.camera_config = r.String("camera_config");
  if (r.Has("tamp_config")) c.tamp_config = r.String("tamp_config");
  return c;
}

}  // namespace

PushEnvConfig ParsePushEnvConfig(const nlohmann::json& params, const std::string& source) {
  if (!params.is_object()) throw FieldError(source, "env", "expected an object");
  const std::set<std::string> allowed = {"name",          "datasets",       "generator",     "blocks",
                                         "starts",        "tau_s",          "tau_work",      "max_pushes",
                                         "invalid_reward", "solved_reward", "skip_solvable_starts", "push_config",
                                         "motion_config", "camera_config",  "tamp_config"};
  for (auto it = params.begin(); it != params.end(); ++it) {
    if (!allowed.count(it.key())) throw FieldError(source, "env." + it.key(), "unknown field");
  }
  const JsonReader r(params, "env", source);
  PushEnvConfig c;
  const int forms = (r.Has("starts") ? 1 : 0) + (r.Has("generator") ? 1 : 0) + (r.Has("datasets") ? 1 : 0);
  if (forms > 1) throw FieldError(source, r.Has("generator") ? "env.generator" : "env.starts",
                                  "give starts, datasets or a generator, not both");
  // the mix of sources
  if (r.Has("starts")) {
    if (r.Has("blocks")) throw FieldError(source, "env.blocks", "only with a generator (in starts: each entry's blocks)");
    c.starts = ParseStarts(r, source);
    return ParseRest(r, source, c);
  }
  // the older forms: a generator, or datasets drawn as one pool
  if (r.Has("generator")) {
    c.generator = CheckedGenerator(r, "generator");
    if (r.Has("blocks")) c.blocks = CheckedBlocks(r.Get("blocks"), source, "env.blocks");
    c.starts = EffectiveStarts(c);
    return ParseRest(r, source, c);
  }
  if (r.Has("blocks")) throw FieldError(source, "env.blocks", "only with a generator");
  if (!r.Has("datasets")) throw FieldError(source, "env.starts", "missing (or the older env.datasets / env.generator)");
  const nlohmann::json& datasets = r.Array("datasets");
  for (size_t i = 0; i < datasets.size(); ++i) {
    c.datasets.push_back(DatasetPath(datasets[i], source, "env.datasets[" + std::to_string(i) + "]"));
  }
  if (c.datasets.empty()) throw FieldError(source, "env.datasets", "needs at least one file");
  c.starts = EffectiveStarts(c);
  return ParseRest(r, source, c);
}

std::vector<StartSource> EffectiveStarts(const PushEnvConfig& c) {
  if (!c.starts.empty()) return c.starts;
  StartSource s;
  if (!c.generator.empty()) {
    s.generator = c.generator;
    s.blocks = {c.blocks};
    s.legacy_seeds = true;
    s.field = "env.generator";
  } else {
    s.datasets = c.datasets;
    s.field = "env.datasets";
  }
  return {s};
}

}  // namespace pushtamp::pusher
