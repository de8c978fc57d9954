#pragma once

#include <random>

#include "engine/rl/env.h"

namespace pushtamp::rl {

struct GridPushParams {
  int rows = 4;
  int cols = 4;
  int cell_px = 3;            // image is (rows * cell_px) x (cols * cell_px)
  int max_steps = 4;
  float step_penalty = 0.05F;        // every step that does not finish
  float wrong_start_penalty = 0.1F;  // a push that does not start on the marker's cell
  float progress_reward = 0.5F;      // times the fraction of the grid's diameter gained towards the goal
  bool mask_start = false;           // mask every start cell but the marker's (an easier, masked variant)
};

// a small image task with the pusher's action shape. a marker and a goal sit on distinct cells
// of a rows x cols grid; the observation is a 2-channel image (marker, goal), each cell
// cell_px x cell_px pixels. the action (sx, sy, ex, ey) is MultiDiscrete(cols, rows, cols, rows):
// a push from the start cell to the end cell. a push that starts on the marker's cell moves the
// marker to the end cell; any other push does nothing. the episode succeeds when the marker
// reaches the goal (reward 1, terminated), and is truncated after max_steps.
class GridPush : public Env {
 public:
  explicit GridPush(GridPushParams params = {});
  std::string name() const override { return "gridpush"; }
  ObsSpec obs_spec() const override;
  ActionSpec action_spec() const override;
  void seed(uint64_t seed) override;
  void reset() override;
  StepResult step(const int* action) override;
  void observe(float* out) const override;
  bool has_action_mask() const override { return params_.mask_start; }
  void action_mask(uint8_t* out) const override;
  std::string save_state() const override;
  void load_state(const std::string& state) override;

  // cells as {col, row}
  int marker_col() const { return marker_[0]; }
  int marker_row() const { return marker_[1]; }
  int goal_col() const { return goal_[0]; }
  int goal_row() const { return goal_[1]; }

 private:
  GridPushParams params_;
  std::mt19937_64 rng_;
  int marker_[2] = {0, 0};
  int goal_[2] = {0, 0};
  int steps_ = 0;
  bool done_ = true;
};

}  // namespace pushtamp::rl
