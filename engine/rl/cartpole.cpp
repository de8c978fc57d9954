#include "engine/rl/cartpole.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "engine/common/error.h"

namespace pushtamp::rl {

CartPole::CartPole(CartPoleParams params) : params_(params) {}

void CartPole::seed(uint64_t seed) {
  rng_.seed(seed);
  reset();
}

void CartPole::reset() {
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (double& s : state_) s = u(rng_);
  steps_ = 0;
  done_ = false;
}

StepResult CartPole::step(const int* action) {
  if (done_) throw Error("cartpole: step() after the episode ended; call reset()");
  const CartPoleParams& p = params_;
  double x = state_[0], x_dot = state_[1], theta = state_[2], theta_dot = state_[3];
  // equations of motion (Florian 2007 / Barto et al. 1983, frictionless)
  const double force = action[0] == 1 ? p.force_N : -p.force_N;
  const double total_mass = p.cart_mass_kg + p.pole_mass_kg;
  const double pole_mass_length = p.pole_mass_kg * p.pole_half_length_m;
  const double cos_t = std::cos(theta), sin_t = std::sin(theta);
  const double temp = (force + pole_mass_length * theta_dot * theta_dot * sin_t) / total_mass;
  const double theta_acc = (p.gravity_mps2 * sin_t - cos_t * temp) /
                           (p.pole_half_length_m * (4.0 / 3.0 - p.pole_mass_kg * cos_t * cos_t / total_mass));
  const double x_acc = temp - pole_mass_length * theta_acc * cos_t / total_mass;
  // explicit euler, in gym's order
  x += p.dt_s * x_dot;
  x_dot += p.dt_s * x_acc;
  theta += p.dt_s * theta_dot;
  theta_dot += p.dt_s * theta_acc;
  state_[0] = x;
  state_[1] = x_dot;
  state_[2] = theta;
  state_[3] = theta_dot;
  ++steps_;

  StepResult r;
  r.reward = 1.0F;
  r.terminated = x < -p.x_limit_m || x > p.x_limit_m || theta < -p.theta_limit_rad || theta > p.theta_limit_rad;
  r.truncated = !r.terminated && steps_ >= p.max_steps;
  r.success = r.truncated;
  done_ = r.terminated || r.truncated;
  return r;
}

void CartPole::observe(float* out) const {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<float>(state_[i]);
}

std::string CartPole::save_state() const {
  std::ostringstream s;
  s << std::setprecision(17) << state_[0] << ' ' << state_[1] << ' ' << state_[2] << ' ' << state_[3] << ' '
    << steps_ << ' ' << (done_ ? 1 : 0) << ' ' << rng_;
  return s.str();
}

void CartPole::load_state(const std::string& state) {
  std::istringstream s(state);
  int done = 0;
  s >> state_[0] >> state_[1] >> state_[2] >> state_[3] >> steps_ >> done >> rng_;
  if (!s) throw Error("cartpole: malformed saved state");
  done_ = done != 0;
}

}  // namespace pushtamp::rl
