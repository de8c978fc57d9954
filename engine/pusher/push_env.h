#pragma once

// the pusher's mdp (paper sec. iii-b, iii-d): observation = the 1 x 100 x 100 binary object image,
// action = MultiDiscrete [21, 31, 21, 31] (start and end cell of engine/push's grid), reward =
// -2 for an invalid push (the solver is not asked), +10 and the episode ends when the solver then
// solves the scene within tau_work (counted solver work; tau_s only caps the wall clock), 0
// otherwise; truncated after max_pushes. starts: drawn from datasets, or generated from drawn seeds.
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/pusher/push_env_config.h"
#include "engine/pusher/push_oracle.h"
#include "engine/pusher/scene_dataset.h"
#include "engine/pusher/start_sampler.h"
#include "engine/rl/env.h"
#include "engine/scene/scene_generators.h"

namespace pushtamp::pusher {

// everything the environments of one run share, loaded once
struct PushEnvShared {
  PushEnvConfig config;
  std::shared_ptr<const robot::RobotModel> model;
  std::vector<DatasetScene> scenes;  // every dataset source's, in the order of config.starts
  scene::GeneratorConfig generator;  // scene_defaults.json
  std::vector<scene::GeneratorConfig> source_generators;  // per source: generator with its region
  std::shared_ptr<const StartSampler> sampler;
  push::PushConfig push;
  motion::MotionConfig motion;
  perception::ObservationConfig observation;
  tamp::TampConfig tamp;
  std::shared_ptr<const tamp::BinPickingFiles> files;
  static std::shared_ptr<const PushEnvShared> Load(const PushEnvConfig& config);
};

class PushEnv : public rl::Env {
 public:
  explicit PushEnv(std::shared_ptr<const PushEnvShared> shared);
  ~PushEnv() override;

  std::string name() const override { return "push"; }
  rl::ObsSpec obs_spec() const override;
  rl::ActionSpec action_spec() const override;
  void seed(uint64_t seed) override;
  void reset() override;
  // throws pushtamp::Error for an action outside the grid
  rl::StepResult step(const int* action) override;
  void observe(float* out) const override;
  std::string save_state() const override;
  void load_state(const std::string& state) override;
  // the start mix's curriculum follows the training progress (the next resets draw by it)
  void set_progress(double progress) override { progress_ = progress; }

  // start an episode from this scene (tests, the workstation); the generator is left as it is
  void reset_to(const scene::Scene& scene);

  const scene::Scene& scene() const { return scene_; }
  int pushes() const { return pushes_; }
  const PushOutcome& last_outcome() const { return last_; }
  // start scenes drawn but skipped because the solver solved them
  int skipped_starts() const { return skipped_starts_; }
  // generated starts whose generator could not place the cubes for the drawn seed (drawn again)
  int unplaceable_starts() const { return unplaceable_starts_; }
  // the dataset scene the episode started from (null after reset_to or with a generator)
  const DatasetScene* start() const { return start_; }
  // with a generator: the seed of the episode's start scene (-1 otherwise)
  int64_t generated_seed() const { return generated_seed_; }
  // the source of config.starts the episode's start was drawn from (-1 after reset_to)
  int start_source() const { return start_source_; }
  // the oracle the pushes run through (its renders and solver)
  PushOracle& oracle() { return *oracle_; }

 private:
  void set_scene(const scene::Scene& scene);
  // the next start scene the generator draws: the dataset's, or a generated one
  scene::Scene DrawStart(const DatasetScene** from, int* source);
  // DrawStart, or nothing when a generator source cannot make the drawn seed's scene
  std::optional<scene::Scene> TryDrawStart(const DatasetScene** from, int* source);

  std::shared_ptr<const PushEnvShared> shared_;
  tamp::Solver solver_;
  std::unique_ptr<PushOracle> oracle_;
  std::mt19937_64 rng_;
  scene::Scene scene_;
  const DatasetScene* start_ = nullptr;
  int64_t generated_seed_ = -1;
  int start_source_ = -1;
  double progress_ = 0;
  perception::Observation observation_;
  int pushes_ = 0;
  int skipped_starts_ = 0;
  int unplaceable_starts_ = 0;
  std::string last_unplaceable_;
  PushOutcome last_;
};

// registers "push" with rl::MakeEnvFactory (call once before loading a pusher training config)
void RegisterPushEnv();

}  // namespace pushtamp::pusher
