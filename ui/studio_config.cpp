#include "ui/studio_config.h"

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::ui {

namespace {

Eigen::Vector4f ReadRgba(const JsonReader& r, const std::string& key) {
  const Eigen::VectorXd v = r.Numbers(key, 4);
  for (int i = 0; i < 4; ++i) {
    if (v[i] < 0.0 || v[i] > 1.0) throw FieldError(r.source(), r.Child(key), "colour components must lie in [0, 1]");
  }
  return v.cast<float>();
}

}  // namespace

Eigen::Vector4f StudioConfig::Colour(const std::string& name) const {
  const auto it = colours.find(name);
  if (it == colours.end()) throw FieldError(source, "colours." + name, "missing colour");
  return it->second;
}

PanelRect StudioConfig::Panel(const std::string& name) const {
  const auto it = layout.find(name);
  if (it == layout.end()) throw FieldError(source, "layout." + name, "missing panel");
  return it->second;
}

StudioConfig LoadStudioConfig(const std::filesystem::path& path) {
  const std::string source = path.string();
  const nlohmann::json j = ParseJsonFile(source);
  const JsonReader root(j, "", source);
  StudioConfig c;
  c.source = source;

  const JsonReader window = root.Object("window");
  c.width_px = static_cast<int>(window.Integer("width_px"));
  c.height_px = static_cast<int>(window.Integer("height_px"));
  if (c.width_px < 320 || c.height_px < 240) throw FieldError(source, "window", "size must be at least 320 x 240");
  c.title = window.String("title");
  c.font_scale = static_cast<float>(window.Positive("font_scale"));

  // every panel must be named, each inside the unit square
  const JsonReader layout = root.Object("layout");
  for (const char* name : {"scene", "plan", "viewport", "log", "observation", "push"}) {
    const Eigen::VectorXd v = layout.Numbers(name, 4);
    if (v.minCoeff() < 0.0 || v[0] + v[2] > 1.0001 || v[1] + v[3] > 1.0001 || v[2] <= 0.0 || v[3] <= 0.0) {
      throw FieldError(source, layout.Child(name), "panel must lie inside [0, 1] x [0, 1] with a positive size");
    }
    c.layout[name] = PanelRect{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]),
                               static_cast<float>(v[3])};
  }

  const JsonReader colours = root.Object("colours");
  for (const char* name : {"background", "floor", "wall", "block", "plate", "selected", "grid", "start_cell",
                           "end_cell", "arrow", "hover", "valid", "invalid", "plan_marker"}) {
    c.colours[name] = ReadRgba(colours, name);
  }

  const JsonReader v = root.Object("view_camera");
  c.view.target_m = v.Numbers("target_m", 3);
  c.view.yaw_deg = v.Number("yaw_deg");
  c.view.pitch_deg = v.Number("pitch_deg");
  c.view.distance_m = v.Positive("distance_m");
  c.view.fov_y_deg = v.Positive("fov_y_deg");
  c.view.near_m = v.Positive("near_m");
  c.view.far_m = v.Positive("far_m");
  c.view.orbit_deg_per_px = v.Positive("orbit_deg_per_px");
  c.view.pan_m_per_px = v.Positive("pan_m_per_px");
  c.view.zoom_per_wheel = v.Positive("zoom_per_wheel");
  c.view.min_distance_m = v.Positive("min_distance_m");
  c.view.max_distance_m = v.Positive("max_distance_m");
  if (c.view.far_m <= c.view.near_m) throw FieldError(source, "view_camera.far_m", "must exceed near_m");

  const JsonReader g = root.Object("push_grid_fallback");
  c.grid_fallback.origin_xy_m = g.Numbers("origin_xy_m", 2);
  c.grid_fallback.cell_m = g.Numbers("cell_m", 2);
  const Eigen::VectorXd cells = g.Numbers("cells", 2);
  // bounded before the casts: a double beyond int's range does not convert
  if (!(cells.minCoeff() >= 1.0 && cells.maxCoeff() <= 10000.0)) {
    throw FieldError(source, "push_grid_fallback.cells", "expected two numbers in 1..10000");
  }
  c.grid_fallback.nx = static_cast<int>(cells[0]);
  c.grid_fallback.ny = static_cast<int>(cells[1]);
  if (c.grid_fallback.nx < 1 || c.grid_fallback.ny < 1 || c.grid_fallback.cell_m.minCoeff() <= 0.0) {
    throw FieldError(source, "push_grid_fallback", "cells and cell sizes must be positive");
  }
  c.grid_fallback.push_height_m = g.Positive("push_height_m");

  const JsonReader obs = root.Object("observation");
  c.zoom_min = static_cast<float>(obs.Positive("zoom_min"));
  c.zoom_max = static_cast<float>(obs.Positive("zoom_max"));
  c.zoom = static_cast<float>(obs.Positive("zoom"));

  const JsonReader gen = root.Object("generator");
  c.generator = gen.String("name");
  c.generator_blocks = static_cast<int>(gen.Integer("blocks"));
  c.generator_seed = static_cast<int>(gen.Integer("seed"));

  c.playback_steps_per_s = root.Positive("playback_steps_per_s");
  c.log_max_lines = static_cast<int>(root.Integer("log_max_lines"));
  if (c.log_max_lines < 1) throw FieldError(source, "log_max_lines", "must be at least 1");
  return c;
}

StudioConfig DefaultStudioConfig() { return LoadStudioConfig(AssetPath("config/studio.json")); }

}  // namespace pushtamp::ui
