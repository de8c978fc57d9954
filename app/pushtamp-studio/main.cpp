// pushtamp-studio: the workstation. a glfw window by default; --headless runs the same ui in an
// egl offscreen context, plays a script of inputs and writes screenshots (docs/studio.md)
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/render/egl_context.h"
#include "ui/headless.h"
#include "ui/script.h"
#include "ui/studio.h"
#include "ui/studio_config.h"
#include "ui/windowed.h"

namespace {

struct Args {
  bool headless = false;
  std::string script, screenshot, scene, config, size, egl = "auto", record;
  int frames = -1;
  bool no_vsync = false;
  bool json = false;
};

void ParseSize(const std::string& text, int* w, int* h) {
  int a = 0, b = 0;
  char x = 0;
  if (std::sscanf(text.c_str(), "%d%c%d", &a, &x, &b) != 3 || (x != 'x' && x != 'X') || a < 64 || b < 64) {
    throw pushtamp::Error("--size: expected WIDTHxHEIGHT (each at least 64), got '" + text + "'");
  }
  *w = a;
  *h = b;
}

void Print(const Args& a, const nlohmann::json& result, const std::string& human) {
  if (a.json) {
    std::printf("%s\n", result.dump().c_str());
  } else {
    std::printf("%s\n", human.c_str());
  }
}

int RunHeadless(const Args& a, const pushtamp::ui::StudioConfig& config) {
  using namespace pushtamp;
  // the script is read before any gl work so its errors come first
  std::unique_ptr<ui::Script> script;
  if (!a.script.empty()) script = std::make_unique<ui::Script>(ui::LoadScript(a.script));
  render::EglOptions egl;
  egl.platform = render::ParseEglPlatform(a.egl);
  ui::HeadlessDriver driver(config.width_px, config.height_px, egl);
  ui::Studio studio(config, a.scene);
  nlohmann::json result;
  result["gl"] = driver.context().description();
  result["size"] = {config.width_px, config.height_px};
  ui::ScriptResult played;
  studio.state().record_path = a.record;
  if (script) {
    played = ui::RunScript(*script, driver, studio);
    result["script"] = a.script;
  }
  // without a script: the default view, settled over a few frames (imgui sizes windows lazily)
  const int extra = a.frames >= 0 ? a.frames : (script ? 0 : 3);
  for (int i = 0; i < extra; ++i) driver.RunFrame(studio);
  std::string screenshot = a.screenshot;
  if (screenshot.empty() && !script) screenshot = "studio.png";
  if (!screenshot.empty()) {
    if (driver.frames() == 0) driver.RunFrame(studio);
    ui::WriteScreenshot(driver, screenshot);
    played.screenshots.push_back(screenshot);
  }
  if (!a.record.empty()) {
    // the teleop panel closes the bag on the frame after the path is cleared
    studio.state().record_path.clear();
    driver.RunFrame(studio);
    result["record"] = a.record;
  }
  result["frames"] = driver.frames();
  result["screenshots"] = played.screenshots;
  result["pushes"] = studio.num_pushes();
  result["log_errors"] = studio.log().num_errors();
  nlohmann::json log = nlohmann::json::array();
  for (const auto& line : studio.log().lines()) {
    log.push_back(std::string(ui::LevelName(line.level)) + ": " + line.text);
  }
  result["log"] = log;
  std::string human = "headless studio: " + std::to_string(driver.frames()) + " frames with " +
                      driver.context().description();
  for (const auto& s : played.screenshots) human += "\nwrote " + s;
  Print(a, result, human);
  return 0;
}

int RunWindow(const Args& a, const pushtamp::ui::StudioConfig& config) {
  using namespace pushtamp;
  if (!a.script.empty()) throw Error("--script needs --headless (scripts feed inputs to the offscreen ui)");
  ui::WindowedOptions options;
  options.scene_path = a.scene;
  options.max_frames = std::max(a.frames, 0);
  options.screenshot_path = a.screenshot;
  options.vsync = !a.no_vsync;
  options.record_path = a.record;
  if (!options.screenshot_path.empty() && options.max_frames == 0) {
    throw Error("--screenshot in a window needs --frames N (the shot is the last frame)");
  }
  const ui::WindowedResult r = ui::RunWindowed(config, options);
  nlohmann::json result;
  result["frames"] = r.frames;
  result["mean_frame_ms"] = r.mean_frame_ms;
  result["max_frame_ms"] = r.max_frame_ms;
  result["max_frame"] = r.max_frame;
  result["startup_ms"] = r.startup_ms;
  result["gl"] = r.gl_renderer;
  char human[300];
  std::snprintf(human, sizeof(human),
                "studio window: start-up %.0f ms, %d frames, %.2f ms per frame, slowest %.1f ms (frame %d), %s",
                r.startup_ms, r.frames, r.mean_frame_ms, r.max_frame_ms, r.max_frame, r.gl_renderer.c_str());
  Print(a, result, human);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pushtamp-studio: the pushtamp workstation (docs/studio.md)"};
  Args a;
  app.add_flag("--headless", a.headless, "no window: an egl offscreen context, scripted inputs, screenshots");
  app.add_option("--script", a.script, "json script of inputs to play (headless only)");
  app.add_option("--screenshot", a.screenshot, "write the last frame as png (headless default: studio.png)");
  app.add_option("--scene", a.scene, "scene json to open instead of the default scene");
  app.add_option("--config", a.config, "studio config (default assets/config/studio.json)");
  app.add_option("--size", a.size, "display size WIDTHxHEIGHT (default from the config)");
  app.add_option("--frames", a.frames, "window: stop after N frames; headless: N extra frames after the script");
  app.add_option("--egl", a.egl, "headless egl platform: auto, device or surfaceless");
  app.add_flag("--no-vsync", a.no_vsync, "window: do not wait for vertical sync");
  app.add_option("--record", a.record, "record the session (teleoperation, pushes, scene changes) to this ros bag");
  app.add_flag("--json", a.json, "print one json object");
  CLI11_PARSE(app, argc, argv);
  try {
    pushtamp::ui::StudioConfig config =
        a.config.empty() ? pushtamp::ui::DefaultStudioConfig() : pushtamp::ui::LoadStudioConfig(a.config);
    if (!a.size.empty()) ParseSize(a.size, &config.width_px, &config.height_px);
    return a.headless ? RunHeadless(a, config) : RunWindow(a, config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushtamp-studio: error: %s\n", e.what());
    return 1;
  }
}
