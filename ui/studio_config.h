#pragma once

#include <filesystem>
#include <map>
#include <string>

#include <Eigen/Core>

namespace pushtamp::ui {

// a panel's place as fractions of the display: x, y, width, height
struct PanelRect {
  float x = 0.0f, y = 0.0f, w = 1.0f, h = 1.0f;
};

struct OrbitDefaults {
  Eigen::Vector3d target_m{0.45, 0.05, 0.05};
  double yaw_deg = -35.0, pitch_deg = 38.0, distance_m = 1.35;
  double fov_y_deg = 45.0, near_m = 0.02, far_m = 8.0;
  double orbit_deg_per_px = 0.3, pan_m_per_px = 0.0015, zoom_per_wheel = 0.9;
  double min_distance_m = 0.15, max_distance_m = 5.0;
};

// the push grid the studio draws until engine/push supplies its own
struct GridFallback {
  Eigen::Vector2d origin_xy_m{0.40, -0.15};
  Eigen::Vector2d cell_m{0.01, 0.01};
  int nx = 21, ny = 31;
  double push_height_m = 0.025;
};

// assets/config/studio.json: layout defaults and colours as data (docs/studio.md)
struct StudioConfig {
  int width_px = 1280, height_px = 720;
  std::string title = "pushtamp studio";
  float font_scale = 1.0f;
  std::map<std::string, PanelRect> layout;     // scene, plan, viewport, log, observation, push
  std::map<std::string, Eigen::Vector4f> colours;
  OrbitDefaults view;
  GridFallback grid_fallback;
  float zoom_min = 1.0f, zoom_max = 8.0f, zoom = 1.0f;
  std::string generator = "interlock";
  int generator_blocks = 5;
  int generator_seed = 0;
  double playback_steps_per_s = 30.0;
  int log_max_lines = 500;

  // a colour by name; throws pushtamp::Error naming the config if absent
  Eigen::Vector4f Colour(const std::string& name) const;
  // a panel rect by name; throws if absent
  PanelRect Panel(const std::string& name) const;
  std::string source;
};

// every field is required; errors name the file and the field
StudioConfig LoadStudioConfig(const std::filesystem::path& path);
// assets/config/studio.json
StudioConfig DefaultStudioConfig();

}  // namespace pushtamp::ui
