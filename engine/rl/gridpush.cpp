#include "engine/rl/gridpush.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "engine/common/error.h"

namespace pushtamp::rl {

void Env::action_mask(uint8_t* out) const {
  std::fill(out, out + action_spec().mask_size(), uint8_t{1});
}

GridPush::GridPush(GridPushParams params) : params_(params) {
  if (params_.rows < 2 || params_.cols < 2 || params_.cell_px < 1 || params_.max_steps < 1) {
    throw Error("gridpush: rows and cols must be >= 2, cell_px and max_steps >= 1");
  }
  // the observation is (rows * cell_px) x (cols * cell_px) floats
  if (params_.rows > 1000 || params_.cols > 1000 || params_.cell_px > 1000 ||
      static_cast<long long>(params_.rows) * params_.cell_px > 4096 ||
      static_cast<long long>(params_.cols) * params_.cell_px > 4096) {
    throw Error("gridpush: rows * cell_px and cols * cell_px must be at most 4096 pixels");
  }
}

ObsSpec GridPush::obs_spec() const {
  return {{2, params_.rows * params_.cell_px, params_.cols * params_.cell_px}};
}

ActionSpec GridPush::action_spec() const { return {{params_.cols, params_.rows, params_.cols, params_.rows}}; }

void GridPush::seed(uint64_t seed) {
  rng_.seed(seed);
  reset();
}

void GridPush::reset() {
  const int cells = params_.rows * params_.cols;
  std::uniform_int_distribution<int> cell(0, cells - 1);
  const int m = cell(rng_);
  int g = cell(rng_);
  while (g == m) g = cell(rng_);
  marker_[0] = m % params_.cols;
  marker_[1] = m / params_.cols;
  goal_[0] = g % params_.cols;
  goal_[1] = g / params_.cols;
  steps_ = 0;
  done_ = false;
}

StepResult GridPush::step(const int* action) {
  if (done_) throw Error("gridpush: step() after the episode ended; call reset()");
  for (int d = 0; d < 4; ++d) {
    const int n = (d % 2 == 0) ? params_.cols : params_.rows;
    if (action[d] < 0 || action[d] >= n) throw Error("gridpush: action out of range");
  }
  const auto distance = [&] { return std::abs(marker_[0] - goal_[0]) + std::abs(marker_[1] - goal_[1]); };
  const float diameter = static_cast<float>(params_.rows + params_.cols - 2);
  StepResult r;
  ++steps_;
  if (action[0] == marker_[0] && action[1] == marker_[1]) {
    const int before = distance();
    marker_[0] = action[2];
    marker_[1] = action[3];
    const int after = distance();
    if (after == 0) {
      r.reward = 1.0F;
      r.terminated = true;
      r.success = true;
    } else {
      r.reward = params_.progress_reward * static_cast<float>(before - after) / diameter - params_.step_penalty;
    }
  } else {
    r.reward = -params_.wrong_start_penalty - params_.step_penalty;
  }
  r.truncated = !r.terminated && steps_ >= params_.max_steps;
  done_ = r.terminated || r.truncated;
  return r;
}

void GridPush::observe(float* out) const {
  const int h = params_.rows * params_.cell_px, w = params_.cols * params_.cell_px;
  std::fill(out, out + 2 * h * w, 0.0F);
  const auto paint = [&](int channel, const int* cell) {
    for (int y = 0; y < params_.cell_px; ++y) {
      for (int x = 0; x < params_.cell_px; ++x) {
        const int py = cell[1] * params_.cell_px + y, px = cell[0] * params_.cell_px + x;
        out[channel * h * w + py * w + px] = 1.0F;
      }
    }
  };
  paint(0, marker_);
  paint(1, goal_);
}

void GridPush::action_mask(uint8_t* out) const {
  const ActionSpec spec = action_spec();
  std::fill(out, out + spec.mask_size(), uint8_t{1});
  if (!params_.mask_start) return;
  // dimension 0 is sx (cols choices), dimension 1 is sy (rows choices)
  for (int c = 0; c < params_.cols; ++c) out[c] = c == marker_[0] ? 1 : 0;
  for (int r = 0; r < params_.rows; ++r) out[params_.cols + r] = r == marker_[1] ? 1 : 0;
}

std::string GridPush::save_state() const {
  std::ostringstream s;
  s << marker_[0] << ' ' << marker_[1] << ' ' << goal_[0] << ' ' << goal_[1] << ' ' << steps_ << ' '
    << (done_ ? 1 : 0) << ' ' << rng_;
  return s.str();
}

void GridPush::load_state(const std::string& state) {
  std::istringstream s(state);
  int marker[2], goal[2], steps = 0, done = 0;
  std::mt19937_64 rng;
  s >> marker[0] >> marker[1] >> goal[0] >> goal[1] >> steps >> done >> rng;
  if (!s) throw Error("gridpush: malformed saved state");
  // the cells index the observation: a state from another grid (or a corrupt one) is refused
  const auto inside = [&](const int* cell) {
    return cell[0] >= 0 && cell[0] < params_.cols && cell[1] >= 0 && cell[1] < params_.rows;
  };
  if (!inside(marker) || !inside(goal) || steps < 0) {
    throw Error("gridpush: saved state outside the " + std::to_string(params_.rows) + " x " +
                std::to_string(params_.cols) + " grid");
  }
  std::copy(marker, marker + 2, marker_);
  std::copy(goal, goal + 2, goal_);
  steps_ = steps;
  done_ = done != 0;
  rng_ = rng;
}

}  // namespace pushtamp::rl
