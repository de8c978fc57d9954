#include "engine/rl/trainer.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/distributed/group.h"
#include "engine/rl/checkpoint_state.h"
#include "engine/rl/rollout_exchange.h"

namespace pushtamp::rl {

Trainer::Trainer(TrainConfig config, const distributed::Group* group) : config_(std::move(config)), group_(group) {
  if (group_ && group_->size() > 1) {
    rank_ = group_->rank();
    ranks_ = group_->size();
  } else {
    group_ = nullptr;
  }
}

int64_t Trainer::steps_per_update() const { return config_.batch_size() * ranks_; }

int64_t Trainer::num_updates() const { return config_.ppo.total_steps / steps_per_update(); }

void Trainer::agree(const std::string& error, const char* what) const {
  if (!group_) {
    if (!error.empty()) throw Error(error);
    return;
  }
  if (group_->AllOk(error.empty())) return;
  throw Error(!error.empty() ? error
                             : std::string("rl trainer: ") + what + " failed on another mpi rank (its message says why)");
}

RankState Trainer::own_state() const {
  std::ostringstream rng;
  rng << rng_;
  return {rng.str(), envs_->save_state()};
}

void Trainer::broadcast_parameters() {
  if (!group_) return;
  const std::string bytes = group_->BroadcastFromRoot(rank_ == 0 ? PackFloats(policy_->flat_parameters()) : "");
  if (rank_ != 0) policy_->set_flat_parameters(UnpackFloats(bytes));
}

Trainer::~Trainer() = default;

void Trainer::initialize() {
  SetTorchThreads(config_.torch_threads);
  const PpoConfig& p = config_.ppo;
  envs_ = std::make_unique<VecEnv>(MakeEnvFactory(config_.env_name, config_.env_params, config_.source), p.num_envs,
                                   config_.env_threads);
  // rank r's environments are r * num_envs.. of all ranks'; its generator is its own
  envs_->seed(config_.seed, rank_ * p.num_envs);
  policy_ = std::make_unique<Policy>(config_.policy, envs_->obs_spec(), envs_->action_spec(), config_.seed);
  updater_ = std::make_unique<PpoUpdater>(*policy_, p);
  buffer_ = RolloutBuffer(p.num_steps, p.num_envs, envs_->obs_spec().size(), envs_->action_spec().dims(),
                          envs_->has_action_mask() ? envs_->action_spec().mask_size() : 0);
  rng_.seed((config_.seed ^ 0x5DEECE66DULL) + static_cast<uint64_t>(rank_) * 0x9E3779B97F4A7C15ULL);
  rank_states_.assign(static_cast<size_t>(ranks_ - 1), RankState{});
  actions_.assign(static_cast<size_t>(p.num_envs * envs_->action_spec().dims()), 0);
  window_.clear();
  history_.clear();
  update_ = 0;
  global_step_ = 0;
  solved_step_ = -1;
  start_ = std::chrono::steady_clock::now();
  initialized_ = true;
  // the same seed makes the same network on every rank; the broadcast makes sure of it
  broadcast_parameters();
}

void Trainer::add_episodes(const std::vector<EpisodeInfo>& episodes) {
  for (const EpisodeInfo& e : episodes) {
    window_.push_back(e);
    if (static_cast<int>(window_.size()) > config_.solve.window) window_.pop_front();
  }
  rollout_episodes_.insert(rollout_episodes_.end(), episodes.begin(), episodes.end());
  finished_this_update_ += static_cast<int>(episodes.size());
}

void Trainer::collect_rollout() {
  const int n = envs_->num_envs();
  const int64_t obs_size = envs_->obs_spec().size();
  const int dims = envs_->action_spec().dims();
  const int mask_size = buffer_.mask_size;
  const float gamma = static_cast<float>(config_.ppo.gamma);
  std::vector<float> final_values(1);
  for (int t = 0; t < buffer_.num_steps; ++t) {
    const size_t row = static_cast<size_t>(t) * static_cast<size_t>(n);
    std::copy(envs_->obs(), envs_->obs() + n * obs_size, buffer_.obs.begin() + static_cast<int64_t>(row) * obs_size);
    const uint8_t* masks = nullptr;
    if (mask_size > 0) {
      std::copy(envs_->masks(), envs_->masks() + n * mask_size, buffer_.masks.begin() + row * mask_size);
      masks = envs_->masks();
    }
    policy_->act(envs_->obs(), masks, n, rng_, false, actions_.data(), buffer_.logprobs.data() + row,
                 buffer_.values.data() + row);
    for (size_t i = 0; i < actions_.size(); ++i) buffer_.actions[row * dims + i] = actions_[i];
    envs_->step(actions_.data());
    // every rank steps as many environments at once
    global_step_ += static_cast<int64_t>(n) * ranks_;
    for (int e = 0; e < n; ++e) {
      float reward = envs_->rewards()[e];
      // a time-limit cut is not a terminal state: bootstrap from the value of where it stopped
      if (envs_->truncated()[e]) {
        policy_->values(envs_->final_obs(e), 1, final_values.data());
        reward += gamma * final_values[0];
      }
      buffer_.rewards[row + e] = reward;
      buffer_.dones[row + e] = (envs_->terminated()[e] || envs_->truncated()[e]) ? 1 : 0;
    }
    add_episodes(envs_->take_finished());
  }
  std::vector<float> last_values(static_cast<size_t>(n));
  policy_->values(envs_->obs(), n, last_values.data());
  ComputeGae(buffer_, last_values.data(), gamma, static_cast<float>(config_.ppo.gae_lambda));
}

UpdateStats Trainer::update() {
  const int64_t updates = num_updates();
  if (!group_) return updater_->update(buffer_, update_, updates, rng_);
  // every rank's transitions, episodes and state to the learner
  const std::vector<std::string> packed =
      group_->GatherToRoot(rank_ == 0 ? std::string() : PackRankRollout(buffer_, rollout_episodes_, RankStateText(own_state())));
  std::string error;
  UpdateStats stats;
  if (rank_ == 0) {
    try {
      std::vector<RankRollout> others;
      for (size_t r = 1; r < packed.size(); ++r) others.push_back(UnpackRankRollout(packed[r]));
      std::vector<const RolloutBuffer*> all = {&buffer_};
      for (size_t r = 0; r < others.size(); ++r) {
        all.push_back(&others[r].buffer);
        rank_states_[r] = ParseRankState(others[r].state);
        // their episodes join the window after rank 0's, in rank order
        for (EpisodeInfo e : others[r].episodes) {
          e.env += static_cast<int>(r + 1) * config_.ppo.num_envs;
          window_.push_back(e);
          if (static_cast<int>(window_.size()) > config_.solve.window) window_.pop_front();
          ++finished_this_update_;
        }
      }
      const RolloutBuffer joined = JoinRollouts(all);
      stats = updater_->update(joined, update_, updates, rng_);
    } catch (const std::exception& e) {
      error = std::string("rl trainer: the update on rank 0: ") + e.what();
    }
  }
  agree(error, "the update");
  broadcast_parameters();
  return stats;
}

Status Trainer::step() {
  if (!initialized_) throw Error("rl trainer: step() before initialize()");
  const int64_t num_updates = this->num_updates();
  if (update_ >= num_updates) return solved() ? Status::SOLVED : Status::TIMEOUT;
  const auto t0 = std::chrono::steady_clock::now();
  finished_this_update_ = 0;
  rollout_episodes_.clear();
  envs_->set_progress(static_cast<double>(update_) / static_cast<double>(num_updates));
  std::string error;
  try {
    collect_rollout();
  } catch (const std::exception& e) {
    if (!group_) throw;
    error = std::string("rl trainer: the rollout on rank ") + std::to_string(rank_) + ": " + e.what();
  }
  agree(error, "the rollout");
  UpdateMetrics m;
  m.ppo = update();
  ++update_;
  const auto t1 = std::chrono::steady_clock::now();

  m.update = update_;
  m.global_step = global_step_;
  m.episodes = finished_this_update_;
  m.window_episodes = static_cast<int>(window_.size());
  for (const EpisodeInfo& e : window_) {
    m.mean_return += e.episode_return;
    m.mean_length += e.length;
    m.success_rate += e.success ? 1.0 : 0.0;
  }
  if (!window_.empty()) {
    m.mean_return /= static_cast<double>(window_.size());
    m.mean_length /= static_cast<double>(window_.size());
    m.success_rate /= static_cast<double>(window_.size());
  }
  m.steps_per_s = static_cast<double>(buffer_.size()) * ranks_ / std::chrono::duration<double>(t1 - t0).count();
  m.wall_s = std::chrono::duration<double>(t1 - start_).count();
  history_.push_back(m);

  // a diverged update (nan or inf loss) ends the run; solved: the window is full and its metric
  // reaches the threshold. rank 0 decides both (it holds the window and the losses) for every rank
  const SolveConfig& s = config_.solve;
  bool failed = false;
  if (rank_ == 0) {
    failed = !std::isfinite(m.ppo.policy_loss) || !std::isfinite(m.ppo.value_loss);
    const double metric = s.metric == "success" ? m.success_rate : m.mean_return;
    if (solved_step_ < 0 && m.window_episodes >= s.window && metric >= s.threshold) solved_step_ = global_step_;
  }
  if (group_) {
    const nlohmann::json verdict = nlohmann::json::parse(
        group_->BroadcastFromRoot(rank_ == 0 ? nlohmann::json{{"failed", failed}, {"solved_step", solved_step_}}.dump() : ""));
    failed = verdict.at("failed").get<bool>();
    solved_step_ = verdict.at("solved_step").get<int64_t>();
  }
  if (failed) return Status::FAILED;
  if (solved() && s.stop_when_solved) return Status::SOLVED;
  if (update_ >= num_updates) return solved() ? Status::SOLVED : Status::TIMEOUT;
  return Status::IN_PROGRESS;
}

Status Trainer::train(const std::function<void(const UpdateMetrics&)>& on_update) {
  if (!initialized_) initialize();
  for (;;) {
    const Status s = step();
    if (on_update && !history_.empty() && history_.back().update == update_) on_update(history_.back());
    if (s != Status::IN_PROGRESS) return s;
  }
}

std::string Trainer::fingerprint() const {
  nlohmann::json j;
  j["env"] = config_.env_name;
  j["env_params"] = config_.env_params;
  j["num_envs"] = config_.ppo.num_envs;
  j["num_steps"] = config_.ppo.num_steps;
  j["policy"] = nlohmann::json::parse(policy_->describe());
  // a run over mpi resumes only with as many ranks (a single process's checkpoint has no field)
  if (ranks_ > 1) j["mpi_ranks"] = ranks_;
  return j.dump();
}

void Trainer::save_checkpoint(const std::filesystem::path& path) const {
  if (!initialized_) throw Error("rl trainer: save_checkpoint() before initialize()");
  if (rank_ != 0) return;
  nlohmann::json s;
  std::ostringstream rng;
  rng << rng_;
  s["rng"] = rng.str();
  s["update"] = update_;
  s["global_step"] = global_step_;
  s["solved_step"] = solved_step_;
  s["envs"] = envs_->save_state();
  for (const EpisodeInfo& e : window_) s["window"].push_back({e.episode_return, e.length, e.success});
  if (!s.contains("window")) s["window"] = nlohmann::json::array();
  for (const RankState& r : rank_states_) s["ranks"].push_back({{"rng", r.rng}, {"envs", r.envs}});
  updater_->save_checkpoint(path, fingerprint(), s.dump());
}

void Trainer::load_checkpoint(const std::filesystem::path& path) {
  if (!initialized_) initialize();
  // rank 0 reads the file (weights, adam state, its own part); the other ranks get their part
  std::string state, error;
  if (rank_ == 0) {
    try {
      state = updater_->load_checkpoint(path, fingerprint());
    } catch (const std::exception& e) {
      if (!group_) throw;
      error = e.what();
    }
  }
  agree(error, "reading the checkpoint");
  if (group_) state = group_->BroadcastFromRoot(state);
  error.clear();
  try {
    const TrainerState s = ParseTrainerState(state);
    if (static_cast<int>(s.ranks.size()) != ranks_ - 1) {
      throw Error("it holds " + std::to_string(s.ranks.size() + 1) + " ranks, this run " + std::to_string(ranks_));
    }
    const std::string& own_rng = rank_ == 0 ? s.rng : s.ranks[static_cast<size_t>(rank_ - 1)].rng;
    std::istringstream rng(own_rng);
    rng >> rng_;
    update_ = s.update;
    global_step_ = s.global_step;
    solved_step_ = s.solved_step;
    envs_->load_state(rank_ == 0 ? s.envs : s.ranks[static_cast<size_t>(rank_ - 1)].envs);
    if (rank_ == 0) {
      window_.assign(s.window.begin(), s.window.end());
      rank_states_ = s.ranks;
    }
  } catch (const std::exception& e) {
    error = FileError(path.string(), std::string("checkpoint trainer state is corrupt: ") + e.what()).what();
    if (!group_) throw Error(error);
  }
  agree(error, "loading the checkpoint");
  broadcast_parameters();
  history_.clear();
}

EvalResult Trainer::evaluate(int episodes, bool greedy, uint64_t seed) const {
  if (!initialized_) throw Error("rl trainer: evaluate() before initialize()");
  const int n = std::min(config_.ppo.num_envs, std::max(episodes, 1));
  VecEnv envs(MakeEnvFactory(config_.env_name, config_.env_params, config_.source), n, config_.env_threads);
  envs.seed(seed);
  std::mt19937_64 rng(seed);
  std::vector<int> actions(static_cast<size_t>(n * envs.action_spec().dims()));
  EvalResult r;
  // every environment runs the same number of episodes, so short episodes are not favoured
  const int quota = (episodes + n - 1) / n;
  std::vector<int> done(static_cast<size_t>(n), 0);
  while (r.episodes < quota * n) {
    policy_->act(envs.obs(), envs.has_action_mask() ? envs.masks() : nullptr, n, rng, greedy, actions.data(), nullptr,
                 nullptr);
    envs.step(actions.data());
    for (const EpisodeInfo& e : envs.take_finished()) {
      if (done[static_cast<size_t>(e.env)] >= quota) continue;
      ++done[static_cast<size_t>(e.env)];
      ++r.episodes;
      r.mean_return += e.episode_return;
      r.mean_length += e.length;
      r.success_rate += e.success ? 1.0 : 0.0;
    }
  }
  r.mean_return /= r.episodes;
  r.mean_length /= r.episodes;
  r.success_rate /= r.episodes;
  return r;
}

}  // namespace pushtamp::rl
