#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pushtamp::rl {

// shape of one observation: {n} for a vector, {channels, height, width} for an image
struct ObsSpec {
  std::vector<int64_t> shape;
  bool is_image() const { return shape.size() == 3; }
  int64_t size() const {
    int64_t n = 1;
    for (int64_t d : shape) n *= d;
    return n;
  }
};

// a Discrete action is a MultiDiscrete with one dimension: nvec = {n}
struct ActionSpec {
  std::vector<int> nvec;
  int dims() const { return static_cast<int>(nvec.size()); }
  // length of a flat action mask: one entry per choice of every dimension
  int mask_size() const {
    int n = 0;
    for (int k : nvec) n += k;
    return n;
  }
};

// outcome of one step; terminated ends the mdp, truncated only cuts the episode (time limit)
struct StepResult {
  float reward = 0.0F;
  bool terminated = false;
  bool truncated = false;
  bool success = false;  // the task's own notion of success, reported per finished episode
};

// one environment. it owns its random generator, seeded by reset(seed); the same seed and
// actions give the same trajectory. observe() writes obs_spec().size() floats.
class Env {
 public:
  virtual ~Env() = default;
  virtual std::string name() const = 0;
  virtual ObsSpec obs_spec() const = 0;
  virtual ActionSpec action_spec() const = 0;

  // reseed the generator and start an episode
  virtual void seed(uint64_t seed) = 0;
  // start a new episode with the generator as it stands
  virtual void reset() = 0;
  virtual StepResult step(const int* action) = 0;
  virtual void observe(float* out) const = 0;

  // optional action mask, mask_size() bytes, 1 = allowed; only called when has_action_mask()
  virtual bool has_action_mask() const { return false; }
  virtual void action_mask(uint8_t* out) const;

  // the training's progress, 0 at its start to 1 at its end, set before every rollout: an env
  // may change what its resets draw with it (a curriculum). it is not part of the state (the
  // trainer sets it again from its update count after a resume)
  virtual void set_progress(double /*progress*/) {}

  // the full state (generator included) as text, so a checkpoint can resume exactly
  virtual std::string save_state() const = 0;
  virtual void load_state(const std::string& state) = 0;
};

// makes one fresh environment (the vector seeds each one itself)
using EnvFactory = std::function<std::unique_ptr<Env>()>;

}  // namespace pushtamp::rl
