#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/rl/env.h"

namespace pushtamp::rl {

struct EpisodeInfo {
  float episode_return = 0.0F;
  int length = 0;
  bool success = false;
  int env = 0;  // which environment of the vector
};

// n environments stepped together, split over worker threads (the calling thread is one of them).
// finished environments reset themselves; a truncated one's last observation is kept in
// final_obs() so its value can be bootstrapped. results do not depend on the thread count.
class VecEnv {
 public:
  VecEnv(const EnvFactory& factory, int num_envs, int num_threads = 1);
  ~VecEnv();
  VecEnv(const VecEnv&) = delete;
  VecEnv& operator=(const VecEnv&) = delete;

  // environment i is seeded from (seed, first_index + i) and reset (an mpi rank's vector starts
  // at its first environment's index among all ranks')
  void seed(uint64_t seed, int first_index = 0);
  void step(const int* actions);  // num_envs() * action_spec().dims() actions
  // Env::set_progress on every environment
  void set_progress(double progress);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  const ObsSpec& obs_spec() const { return obs_spec_; }
  const ActionSpec& action_spec() const { return action_spec_; }
  bool has_action_mask() const { return has_mask_; }
  const std::string& env_name() const { return name_; }

  // current observations [num_envs * obs size] and masks [num_envs * mask size]
  const float* obs() const { return obs_.data(); }
  const uint8_t* masks() const { return masks_.data(); }
  // of the last step()
  const std::vector<float>& rewards() const { return rewards_; }
  const std::vector<uint8_t>& terminated() const { return terminated_; }
  const std::vector<uint8_t>& truncated() const { return truncated_; }
  const float* final_obs(int env) const { return final_obs_.data() + env * obs_spec_.size(); }

  // episodes finished since the last call, in environment order
  std::vector<EpisodeInfo> take_finished();

  std::string save_state() const;
  void load_state(const std::string& state);

 private:
  void step_range(int worker);
  void run_parallel();
  void worker_loop(int worker);
  void refresh(int env);

  std::vector<std::unique_ptr<Env>> envs_;
  ObsSpec obs_spec_;
  ActionSpec action_spec_;
  bool has_mask_ = false;
  std::string name_;
  std::vector<float> obs_, final_obs_, rewards_;
  std::vector<uint8_t> masks_, terminated_, truncated_;
  std::vector<float> running_return_;
  std::vector<int> running_length_;
  std::vector<std::vector<EpisodeInfo>> finished_;
  const int* actions_ = nullptr;

  // worker pool
  int num_threads_ = 1;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::vector<std::exception_ptr> errors_;
};

}  // namespace pushtamp::rl
