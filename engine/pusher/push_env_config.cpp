#include "engine/pusher/push_env_config.h"

#include <filesystem>
#include <set>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::pusher {

namespace {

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
                                         "tau_s",         "tau_work",       "max_pushes",    "invalid_reward",
                                         "solved_reward", "skip_solvable_starts", "push_config", "motion_config",
                                         "camera_config", "tamp_config"};
  for (auto it = params.begin(); it != params.end(); ++it) {
    if (!allowed.count(it.key())) throw FieldError(source, "env." + it.key(), "unknown field");
  }
  const JsonReader r(params, "env", source);
  PushEnvConfig c;
  // the start scenes: datasets, or a generator
  if (r.Has("generator")) {
    if (r.Has("datasets")) throw FieldError(source, "env.generator", "give datasets or a generator, not both");
    c.generator = r.String("generator");
    const std::set<std::string> generators = {"uniform", "interlock", "cluster", "dropped"};
    if (!generators.count(c.generator)) {
      throw FieldError(source, "env.generator", "unknown generator '" + c.generator +
                                                    "' (expected uniform, interlock, cluster or dropped)");
    }
    if (r.Has("blocks")) {
      const long long n = r.Integer("blocks");
      if (n < 1 || n > 64) throw FieldError(source, "env.blocks", "expected 1..64");
      c.blocks = static_cast<int>(n);
    }
    return ParseRest(r, source, c);
  }
  if (r.Has("blocks")) throw FieldError(source, "env.blocks", "only with a generator");
  const nlohmann::json& datasets = r.Array("datasets");
  for (size_t i = 0; i < datasets.size(); ++i) {
    if (!datasets[i].is_string()) throw FieldError(source, "env.datasets[" + std::to_string(i) + "]", "expected a path");
    std::filesystem::path p = datasets[i].get<std::string>();
    // relative paths are relative to the config file
    if (p.is_relative()) p = std::filesystem::path(source).parent_path() / p;
    c.datasets.push_back(p.lexically_normal().string());
  }
  if (c.datasets.empty()) throw FieldError(source, "env.datasets", "needs at least one file");
  return ParseRest(r, source, c);
}

}  // namespace pushtamp::pusher
