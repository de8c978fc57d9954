#include "engine/push/push_config.h"

#include <cmath>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::push {

void CheckAction(const PushGrid& grid, const PushAction& a) {
  auto check = [](int value, int cells, const char* name) {
    if (value < 0 || value >= cells) {
      throw Error(std::string("push action: ") + name + " = " + std::to_string(value) + " is outside the grid [0, " +
                  std::to_string(cells - 1) + "]");
    }
  };
  check(a.sx, grid.cells_x, "sx");
  check(a.sy, grid.cells_y, "sy");
  check(a.ex, grid.cells_x, "ex");
  check(a.ey, grid.cells_y, "ey");
}

PushConfig LoadPushConfig(const std::filesystem::path& path) {
  const std::string source = path.string();
  const nlohmann::json j = ParseJsonFile(source);
  const JsonReader r(j, "", source);
  PushConfig c;
  const JsonReader grid = r.Object("grid");
  c.grid.origin_xy_m = grid.Numbers("origin_xy_m", 2);
  c.grid.cell_m = grid.Positive("cell_m");
  const Eigen::VectorXd cells = grid.Numbers("cells", 2);
  // bounded before the casts: a double beyond int's range does not convert
  if (!(cells[0] >= 1 && cells[1] >= 1 && cells[0] <= 10000 && cells[1] <= 10000) || cells[0] != std::floor(cells[0]) ||
      cells[1] != std::floor(cells[1])) {
    throw FieldError(source, "grid.cells", "expected two whole numbers in 1..10000");
  }
  c.grid.cells_x = static_cast<int>(cells[0]);
  c.grid.cells_y = static_cast<int>(cells[1]);
  c.push_height_m = r.Positive("push_height_m");
  c.safe_height_m = r.Positive("safe_height_m");
  if (c.safe_height_m <= c.push_height_m) throw FieldError(source, "safe_height_m", "must be above push_height_m");
  c.push_speed_mps = r.Positive("push_speed_mps");
  c.approach_speed_mps = r.Positive("approach_speed_mps");
  c.finger_m = r.NonNegative("finger_m");
  c.settle_s = r.NonNegative("settle_s");
  c.ik_attempts = static_cast<int>(r.Integer("ik_attempts"));
  if (c.ik_attempts < 1) throw FieldError(source, "ik_attempts", "must be >= 1");
  c.reset_scene_after_wall_hit = r.Bool("reset_scene_after_wall_hit");
  if (r.Has("scene_starts_at_rest")) c.scene_starts_at_rest = r.Bool("scene_starts_at_rest");
  if (r.Has("retreat_check_rise_m")) c.retreat_check_rise_m = r.NonNegative("retreat_check_rise_m");
  if (r.Has("retreat_clearance_m")) c.retreat_clearance_m = r.NonNegative("retreat_clearance_m");
  if (r.Has("transit_wall_cap_s")) c.transit_wall_cap_s = r.Positive("transit_wall_cap_s");
  return c;
}

PushConfig DefaultPushConfig() { return LoadPushConfig(AssetPath("config/push.json")); }

}  // namespace pushtamp::push
