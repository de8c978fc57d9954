#include "engine/rl/vec_env.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"

namespace pushtamp::rl {

namespace {

// splitmix64: decorrelates the per-environment seeds
uint64_t Mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

VecEnv::VecEnv(const EnvFactory& factory, int num_envs, int num_threads) {
  if (num_envs < 1) throw Error("vec env: num_envs must be >= 1");
  for (int i = 0; i < num_envs; ++i) envs_.push_back(factory());
  obs_spec_ = envs_[0]->obs_spec();
  action_spec_ = envs_[0]->action_spec();
  has_mask_ = envs_[0]->has_action_mask();
  name_ = envs_[0]->name();
  const auto n = static_cast<size_t>(num_envs);
  obs_.assign(n * obs_spec_.size(), 0.0F);
  final_obs_.assign(n * obs_spec_.size(), 0.0F);
  masks_.assign(n * action_spec_.mask_size(), 1);
  rewards_.assign(n, 0.0F);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  running_return_.assign(n, 0.0F);
  running_length_.assign(n, 0);
  finished_.assign(n, {});
  num_threads_ = std::clamp(num_threads, 1, num_envs);
  errors_.assign(static_cast<size_t>(num_threads_), nullptr);
  for (int w = 1; w < num_threads_; ++w) threads_.emplace_back([this, w] { worker_loop(w); });
  seed(0);
}

VecEnv::~VecEnv() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void VecEnv::seed(uint64_t seed, int first_index) {
  for (int i = 0; i < num_envs(); ++i) {
    envs_[i]->seed(Mix(seed * 0x100000001B3ULL + static_cast<uint64_t>(first_index + i)));
    running_return_[i] = 0.0F;
    running_length_[i] = 0;
    finished_[i].clear();
    refresh(i);
  }
}

void VecEnv::set_progress(double progress) {
  for (auto& e : envs_) e->set_progress(progress);
}

void VecEnv::refresh(int env) {
  envs_[env]->observe(obs_.data() + env * obs_spec_.size());
  if (has_mask_) envs_[env]->action_mask(masks_.data() + env * action_spec_.mask_size());
}

void VecEnv::step_range(int worker) {
  const int dims = action_spec_.dims();
  for (int i = worker; i < num_envs(); i += num_threads_) {
    Env& env = *envs_[i];
    const StepResult r = env.step(actions_ + i * dims);
    rewards_[i] = r.reward;
    terminated_[i] = r.terminated ? 1 : 0;
    truncated_[i] = r.truncated ? 1 : 0;
    running_return_[i] += r.reward;
    running_length_[i] += 1;
    if (r.terminated || r.truncated) {
      env.observe(final_obs_.data() + i * obs_spec_.size());
      finished_[i].push_back({running_return_[i], running_length_[i], r.success, i});
      running_return_[i] = 0.0F;
      running_length_[i] = 0;
      env.reset();
    }
    refresh(i);
  }
}

void VecEnv::worker_loop(int worker) {
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    try {
      step_range(worker);
    } catch (...) {
      errors_[worker] = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_cv_.notify_one();
    }
  }
}

void VecEnv::run_parallel() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = num_threads_ - 1;
    ++generation_;
  }
  start_cv_.notify_all();
  try {
    step_range(0);
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return pending_ == 0; });
  }
  for (std::exception_ptr& e : errors_) {
    if (e) {
      std::exception_ptr first = e;
      for (std::exception_ptr& x : errors_) x = nullptr;
      std::rethrow_exception(first);
    }
  }
}

void VecEnv::step(const int* actions) {
  actions_ = actions;
  if (num_threads_ == 1) {
    step_range(0);
  } else {
    run_parallel();
  }
}

std::vector<EpisodeInfo> VecEnv::take_finished() {
  std::vector<EpisodeInfo> out;
  for (auto& f : finished_) {
    out.insert(out.end(), f.begin(), f.end());
    f.clear();
  }
  return out;
}

std::string VecEnv::save_state() const {
  nlohmann::json j;
  j["env"] = name_;
  j["num_envs"] = num_envs();
  for (int i = 0; i < num_envs(); ++i) {
    j["envs"].push_back({{"state", envs_[i]->save_state()},
                         {"return", running_return_[i]},
                         {"length", running_length_[i]}});
  }
  return j.dump();
}

void VecEnv::load_state(const std::string& state) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(state);
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("vec env: saved state is not valid json: ") + e.what());
  }
  if (!j.is_object()) throw Error("vec env: saved state is not a json object");
  const std::string env = j.contains("env") && j["env"].is_string() ? j["env"].get<std::string>() : "";
  const long long n = j.contains("num_envs") && j["num_envs"].is_number_integer() ? j["num_envs"].get<long long>() : -1;
  if (env != name_ || n != num_envs()) {
    throw Error("vec env: saved state is for " + std::to_string(n) + " x '" + env + "', this is " +
                std::to_string(num_envs()) + " x '" + name_ + "'");
  }
  const nlohmann::json& envs = j["envs"];
  if (!envs.is_array() || static_cast<long long>(envs.size()) != n) {
    throw Error("vec env: saved state lacks one entry per environment");
  }
  // the entries' shape is checked before any environment changes (each env checks its own text)
  for (const nlohmann::json& e : envs) {
    if (!e.is_object() || !e.contains("state") || !e["state"].is_string() || !e.contains("return") ||
        !e["return"].is_number() || !e.contains("length") || !e["length"].is_number_integer() ||
        e["length"].get<long long>() < 0 || e["length"].get<long long>() > INT32_MAX) {
      throw Error("vec env: a saved environment entry is not {state, return, length}");
    }
  }
  for (int i = 0; i < num_envs(); ++i) {
    const auto& e = envs[static_cast<size_t>(i)];
    envs_[i]->load_state(e["state"].get<std::string>());
    running_return_[i] = e["return"].get<float>();
    running_length_[i] = static_cast<int>(e["length"].get<long long>());
    finished_[i].clear();
    refresh(i);
  }
}

}  // namespace pushtamp::rl
