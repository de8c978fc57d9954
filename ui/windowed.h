#pragma once

#include <string>

#include "ui/studio_config.h"

namespace pushtamp::ui {

struct WindowedOptions {
  std::string scene_path;       // "" = the default scene
  int max_frames = 0;           // stop after this many frames; 0 = until the window closes
  std::string screenshot_path;  // if set, the last frame's window contents as a png
  bool vsync = true;
  std::string record_path;      // if set, the teleop panel records the session to this ros bag
};

struct WindowedResult {
  int frames = 0;
  double mean_frame_ms = 0.0;
  double max_frame_ms = 0.0;  // the slowest frame but the last (start to start), and which
  int max_frame = -1;
  double startup_ms = 0.0;  // making the Studio (robot, renderer, backends, first scene) before frame 0
  std::string gl_renderer;
};

// a glfw window (opengl 3.3 core) with imgui's glfw and opengl3 backends, running the Studio.
// throws pushtamp::Error when glfw cannot open a window (no display) or the scene is bad
WindowedResult RunWindowed(const StudioConfig& config, const WindowedOptions& options);

}  // namespace pushtamp::ui
