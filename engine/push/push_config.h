#pragma once

#include <filesystem>
#include <string>

#include <Eigen/Core>

namespace pushtamp::push {

// the grid of push cells over the bin: cell (i, j) has its centre at origin + (i, j) * cell_m
struct PushGrid {
  Eigen::Vector2d origin_xy_m{0.40, -0.15};
  double cell_m = 0.01;
  int cells_x = 21, cells_y = 31;

  Eigen::Vector2d CellCentre(int i, int j) const { return origin_xy_m + cell_m * Eigen::Vector2d(i, j); }
};

// the pusher's action: start cell (sx, sy) and end cell (ex, ey)
struct PushAction {
  int sx = 0, sy = 0, ex = 0, ey = 0;
  bool operator==(const PushAction&) const = default;
};

// throws pushtamp::Error naming the index that lies outside the grid
void CheckAction(const PushGrid& grid, const PushAction& action);

struct PushConfig {
  PushGrid grid;
  double push_height_m = 0.025;     // tool centre height along the push line (block mid-height)
  double safe_height_m = 0.15;      // approach and retreat height, above walls and cubes
  double push_speed_mps = 0.10;     // tool speed along the push line
  double approach_speed_mps = 0.25; // tool speed going down and up
  double finger_m = 0.0;            // fingers closed
  double settle_s = 1.0;            // most time the blocks get to come to rest after the push
  int ik_attempts = 30;
  bool reset_scene_after_wall_hit = true;
  // the scene a push starts from is at rest: its blocks and walls start asleep in bullet and
  // wake when touched (sim::WorldOptions::start_asleep)
  bool scene_starts_at_rest = true;
  // once the hand has risen retreat_check_rise_m on the way up, the rest of the retreat is not
  // stepped when every remaining pose keeps retreat_clearance_m from every body and no body
  // moves fast enough to close that gap meanwhile: the robot is put at the end at once
  // (0 clearance: always step the whole retreat)
  double retreat_check_rise_m = 0.05;
  double retreat_clearance_m = 0.02;
  // the transit's ompl plan stops on motion.json's counted budget (max_validity_checks): that
  // decides Valid_i. this wall clock is only a safety cap, generous enough never to be reached
  // (motion.json's time_limit_s does not apply to the transit); a transit it cut is flagged
  // (PushResult::transit_wall_capped) and counted (WallCappedTransits())
  double transit_wall_cap_s = 60.0;
};

PushConfig LoadPushConfig(const std::filesystem::path& path);
PushConfig DefaultPushConfig();  // assets/config/push.json

}  // namespace pushtamp::push
