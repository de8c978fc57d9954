#include "ui/script.h"

#include <cfloat>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/perception/images.h"
#include "ui/headless.h"
#include "ui/keys.h"
#include "ui/studio.h"

namespace pushtamp::ui {

namespace {

// the fields each action takes: name -> required?
const std::map<std::string, std::map<std::string, bool>>& Actions() {
  static const std::map<std::string, std::map<std::string, bool>> actions = {
      {"load_scene", {{"path", true}}},
      {"save_scene", {{"path", true}}},
      {"generate", {{"generator", false}, {"blocks", false}, {"seed", false}}},
      {"click", {{"widget", true}, {"at", false}, {"button", false}, {"shift", false}}},
      {"click_cell", {{"cell", true}}},
      {"execute_push", {}},
      {"undo_push", {}},
      {"step_plan", {{"count", false}}},
      {"key", {{"key", true}}},
      {"drag", {{"widget", true}, {"from", true}, {"to", true}, {"button", false}}},
      {"wheel", {{"widget", true}, {"delta", true}}},
      {"hover", {{"widget", true}, {"at", false}}},
      {"wait_plan", {{"timeout_s", false}}},
      {"frames", {{"count", true}}},
      {"show_panel", {{"title", true}}},
      {"screenshot", {{"path", true}}},
  };
  return actions;
}

int ButtonIndex(const ScriptStep& step) {
  if (!step.fields.contains("button")) return 0;
  const std::string b = step.fields["button"];
  return b == "left" ? 0 : b == "right" ? 1 : 2;
}

// the frames one step runs through
class Player {
 public:
  Player(HeadlessDriver& driver, Studio& studio) : driver_(driver), studio_(studio) {}

  void Frame() { driver_.RunFrame(studio_); }

  const WidgetRect& Widget(const ScriptStep& step, const std::string& name) {
    const WidgetRect* r = studio_.widgets().Find(name);
    if (!r) {
      std::string known;
      for (const auto& n : studio_.widgets().Names()) known += (known.empty() ? "" : ", ") + n;
      throw Error(step.where + " (" + step.action + "): unknown widget '" + name + "'; widgets: " + known);
    }
    if (!r->enabled) {
      std::string why;
      if (name.rfind("push.", 0) == 0 && !studio_.push_backend().available()) why = ": " + studio_.push_backend().status();
      if (name.rfind("plan.", 0) == 0 && !studio_.plan_backend().available()) why = ": " + studio_.plan_backend().status();
      throw Error(step.where + " (" + step.action + "): widget '" + name + "' is disabled" + why);
    }
    return *r;
  }

  // hover, press, release, then one frame to show the result
  void ClickAt(float x, float y, int button) {
    driver_.MoveMouse(x, y);
    Frame();
    driver_.SetMouseButton(button, true);
    Frame();
    driver_.SetMouseButton(button, false);
    Frame();
    Frame();
  }

  void ClickWidget(const ScriptStep& step, const std::string& name, int button = 0) {
    Frame();  // lay out with the current state so the rect is fresh
    const WidgetRect& r = Widget(step, name);
    float x = r.cx(), y = r.cy();
    if (step.fields.contains("at")) {
      x = r.x0 + step.fields["at"][0].get<float>() * (r.x1 - r.x0);
      y = r.y0 + step.fields["at"][1].get<float>() * (r.y1 - r.y0);
    }
    ClickAt(x, y, button);
  }

  // an action that logs an error fails the step with that error
  void CheckNoNewError(const ScriptStep& step, int errors_before) {
    if (studio_.log().num_errors() > errors_before) {
      throw Error(step.where + " (" + step.action + "): " + studio_.log().last_error());
    }
  }

  HeadlessDriver& driver_;
  Studio& studio_;
};

}  // namespace

Script ParseScript(const nlohmann::json& json, const std::string& source) {
  const JsonReader root(json, "", source);
  const nlohmann::json& steps = root.Array("steps");
  Script script;
  script.source = source;
  for (size_t i = 0; i < steps.size(); ++i) {
    const std::string field = "steps[" + std::to_string(i) + "]";
    if (!steps[i].is_object()) throw FieldError(source, field, "expected an object {\"do\": ...}");
    const JsonReader r(steps[i], field, source);
    ScriptStep step;
    step.action = r.String("do");
    step.where = source + ": " + field;
    const auto it = Actions().find(step.action);
    if (it == Actions().end()) {
      std::string known;
      for (const auto& [name, f] : Actions()) known += (known.empty() ? "" : ", ") + name;
      throw FieldError(source, r.Child("do"), "unknown action '" + step.action + "'; actions: " + known);
    }
    for (const auto& [key, value] : steps[i].items()) {
      if (key != "do" && !it->second.count(key)) {
        throw FieldError(source, r.Child(key), "'" + step.action + "' takes no field '" + key + "'");
      }
    }
    for (const auto& [key, required] : it->second) {
      if (required && !steps[i].contains(key)) throw FieldError(source, r.Child(key), "missing field");
    }
    // types
    for (const char* key : {"path", "widget", "generator", "key", "button", "title"}) {
      if (steps[i].contains(key)) r.String(key);
    }
    if (steps[i].contains("button")) {
      const std::string b = steps[i]["button"];
      if (b != "left" && b != "right" && b != "middle") {
        throw FieldError(source, r.Child("button"), "expected \"left\", \"right\" or \"middle\"");
      }
    }
    for (const char* key : {"blocks", "seed", "count"}) {
      if (steps[i].contains(key) && r.Integer(key) < 0) throw FieldError(source, r.Child(key), "must not be negative");
    }
    if (steps[i].contains("cell")) r.Numbers("cell", 2);
    for (const char* key : {"at", "from", "to"}) {
      if (steps[i].contains(key)) {
        const Eigen::VectorXd v = r.Numbers(key, 2);
        if (v.minCoeff() < 0.0 || v.maxCoeff() > 1.0) {
          throw FieldError(source, r.Child(key), "expected fractions [fx, fy] of the widget, each in [0, 1]");
        }
      }
    }
    if (steps[i].contains("delta")) r.Number("delta");
    if (steps[i].contains("timeout_s")) r.Positive("timeout_s");
    if (steps[i].contains("shift")) r.Bool("shift");
    if (steps[i].contains("key")) {
      bool ctrl = false;
      if (keys::KeyFromName(steps[i]["key"].get<std::string>().c_str(), &ctrl) < 0) {
        throw FieldError(source, r.Child("key"), "unknown key '" + steps[i]["key"].get<std::string>() +
                                                     "' (letters, space, left, right, up, down, escape, enter, "
                                                     "tab, backspace, delete, home, end; prefix ctrl+)");
      }
    }
    step.fields = steps[i];
    script.steps.push_back(step);
  }
  return script;
}

Script LoadScript(const std::filesystem::path& path) {
  return ParseScript(ParseJsonFile(path.string()), path.string());
}

void WriteScreenshot(const HeadlessDriver& driver, const std::filesystem::path& path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  perception::SaveRgbPng(path, driver.Screenshot());
}

ScriptResult RunScript(const Script& script, HeadlessDriver& driver, Studio& studio) {
  Player p(driver, studio);
  ScriptResult result;
  const int frames_before = driver.frames();
  for (const ScriptStep& step : script.steps) {
    const nlohmann::json& f = step.fields;
    const int errors_before = studio.log().num_errors();
    if (step.action == "load_scene" || step.action == "save_scene") {
      // the path goes into the scene panel's field, then the button is clicked
      p.Frame();
      studio.set_scene_path(f["path"].get<std::string>());
      p.ClickWidget(step, step.action == "load_scene" ? "scene.load" : "scene.save");
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "generate") {
      p.Frame();
      const std::string generator = f.value("generator", studio.config().generator);
      const int blocks = f.value("blocks", studio.config().generator_blocks);
      const int seed = f.value("seed", studio.config().generator_seed);
      if (!studio.GenerateScene(generator, blocks, seed)) p.CheckNoNewError(step, errors_before);
      p.Frame();
    } else if (step.action == "click") {
      const bool shift = f.value("shift", false);
      driver.SetShift(shift);
      p.ClickWidget(step, f["widget"].get<std::string>(), ButtonIndex(step));
      driver.SetShift(false);
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "click_cell") {
      const int ix = f["cell"][0].get<int>(), iy = f["cell"][1].get<int>();
      p.Frame();
      p.Widget(step, "push.grid");
      const auto at = studio.PushCellOnScreen(ix, iy);
      if (!at) {
        throw Error(step.where + " (click_cell): cell (" + std::to_string(ix) + ", " + std::to_string(iy) +
                    ") is outside the " + std::to_string(studio.push_grid().nx) + " x " +
                    std::to_string(studio.push_grid().ny) + " push grid");
      }
      p.ClickAt(at->x(), at->y(), 0);
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "execute_push") {
      p.ClickWidget(step, "push.execute");
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "undo_push") {
      p.ClickWidget(step, "push.undo");
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "step_plan") {
      const int count = f.value("count", 1);
      for (int k = 0; k < count; ++k) p.ClickWidget(step, "plan.step");
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "key") {
      bool ctrl = false;
      const int key = keys::KeyFromName(f["key"].get<std::string>().c_str(), &ctrl);
      driver.SetCtrl(ctrl);
      driver.SetKey(key, true);
      p.Frame();
      driver.SetKey(key, false);
      driver.SetCtrl(false);
      p.Frame();
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "drag") {
      p.Frame();
      const WidgetRect& r = p.Widget(step, f["widget"].get<std::string>());
      const int button = ButtonIndex(step);
      auto at = [&](const nlohmann::json& v) {
        return std::pair<float, float>(r.x0 + v[0].get<float>() * (r.x1 - r.x0), r.y0 + v[1].get<float>() * (r.y1 - r.y0));
      };
      const auto [x0, y0] = at(f["from"]);
      const auto [x1, y1] = at(f["to"]);
      driver.MoveMouse(x0, y0);
      p.Frame();
      driver.SetMouseButton(button, true);
      p.Frame();
      constexpr int kSteps = 8;
      for (int k = 1; k <= kSteps; ++k) {
        driver.MoveMouse(x0 + (x1 - x0) * k / kSteps, y0 + (y1 - y0) * k / kSteps);
        p.Frame();
      }
      driver.SetMouseButton(button, false);
      p.Frame();
    } else if (step.action == "wheel") {
      p.Frame();
      const WidgetRect& r = p.Widget(step, f["widget"].get<std::string>());
      driver.MoveMouse(r.cx(), r.cy());
      p.Frame();
      driver.Wheel(f["delta"].get<float>());
      p.Frame();
    } else if (step.action == "hover") {
      p.Frame();
      const WidgetRect& r = p.Widget(step, f["widget"].get<std::string>());
      float x = r.cx(), y = r.cy();
      if (f.contains("at")) {
        x = r.x0 + f["at"][0].get<float>() * (r.x1 - r.x0);
        y = r.y0 + f["at"][1].get<float>() * (r.y1 - r.y0);
      }
      driver.MoveMouse(x, y);
      p.Frame();
      p.Frame();
    } else if (step.action == "wait_plan") {
      // frames until the solver finishes; the timeout is wall-clock seconds
      const double timeout_s = f.value("timeout_s", 120.0);
      const auto start = std::chrono::steady_clock::now();
      p.Frame();
      while (studio.solving()) {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) {
          studio.CancelSolve();
          throw Error(step.where + " (wait_plan): the solver did not finish within " + std::to_string(timeout_s) +
                      " s");
        }
        p.Frame();
      }
      p.Frame();
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "show_panel") {
      // brings a tab to the front (Studio::ShowPanel), then two frames to draw it
      const std::string title = f["title"].get<std::string>();
      if (!studio.ShowPanel(title)) throw Error(step.where + " (show_panel): no panel titled '" + title + "'");
      p.Frame();
      p.Frame();
    } else if (step.action == "frames") {
      for (int k = 0; k < f["count"].get<int>(); ++k) p.Frame();
    } else if (step.action == "screenshot") {
      // the mouse leaves the display first so no hover tooltip covers what is shown
      driver.MoveMouse(-FLT_MAX, -FLT_MAX);
      p.Frame();
      p.Frame();
      const std::string path = f["path"];
      WriteScreenshot(driver, path);
      result.screenshots.push_back(path);
    }
  }
  result.frames = driver.frames() - frames_before;
  return result;
}

}  // namespace pushtamp::ui
