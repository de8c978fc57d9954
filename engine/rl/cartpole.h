#pragma once

#include <random>

#include "engine/rl/env.h"

namespace pushtamp::rl {

// physical constants of the cart-pole (Barto, Sutton & Anderson 1983; as in gym CartPole-v1)
struct CartPoleParams {
  double gravity_mps2 = 9.8;
  double cart_mass_kg = 1.0;
  double pole_mass_kg = 0.1;
  double pole_half_length_m = 0.5;
  double force_N = 10.0;
  double dt_s = 0.02;
  double x_limit_m = 2.4;
  double theta_limit_rad = 12.0 * 2.0 * 3.14159265358979323846 / 360.0;
  int max_steps = 500;
};

// balance a pole on a cart: observation {x, x_dot, theta, theta_dot}, Discrete(2) action
// (push left / right), reward 1 per step, terminated when the pole or cart leave their limits,
// truncated at max_steps. dynamics integrated with explicit euler, as in the published equations.
class CartPole : public Env {
 public:
  explicit CartPole(CartPoleParams params = {});
  std::string name() const override { return "cartpole"; }
  ObsSpec obs_spec() const override { return {{4}}; }
  ActionSpec action_spec() const override { return {{2}}; }
  void seed(uint64_t seed) override;
  void reset() override;
  StepResult step(const int* action) override;
  void observe(float* out) const override;
  std::string save_state() const override;
  void load_state(const std::string& state) override;

  // the state {x_m, x_dot_mps, theta_rad, theta_dot_radps}
  const double* state() const { return state_; }

 private:
  CartPoleParams params_;
  std::mt19937_64 rng_;
  double state_[4] = {0, 0, 0, 0};
  int steps_ = 0;
  bool done_ = true;
};

}  // namespace pushtamp::rl
