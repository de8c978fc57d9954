#include "ui/script.h"

#include <cfloat>
#include <chrono>
#include <thread>
#include <cmath>
#include <map>
#include <set>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/perception/images.h"
#include "ui/gamepad.h"
#include "ui/headless.h"
#include "ui/keys.h"
#include "ui/studio.h"

namespace pushtamp::ui {

namespace {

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

  // a frame while waiting for background work: at most 20 a second of wall clock, so the
  // workers get the cpu that drawing frames nobody looks at would take (studio time still
  // advances 1/60 s a frame)
  void WaitingFrame() {
    const auto next = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
    Frame();
    std::this_thread::sleep_until(next);
  }

  // frames until pred() holds; fails naming the step after timeout_s of wall clock
  template <class Pred>
  void WaitUntil(const ScriptStep& step, Pred pred, const std::string& what) {
    const double timeout_s = step.fields.value("timeout_s", 120.0);
    const auto start = std::chrono::steady_clock::now();
    Frame();
    while (!pred()) {
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) {
        throw Error(step.where + " (" + step.action + "): " + what + " did not happen within " +
                    std::to_string(timeout_s) + " s");
      }
      WaitingFrame();
    }
    Frame();
  }

  // a job a click, key or drag may start (a teleop panel action: "teleop"; Generate on a dropped
  // scene: "scene.generate"): frames until its result is applied, so the next step sees it;
  // nothing when none runs
  void WaitForStartedJobs(const ScriptStep& step) {
    for (const char* job : {"teleop", "scene.generate"}) {
      if (!studio_.jobs().busy(job)) continue;
      WaitUntil(step, [&] { return !studio_.jobs().busy(job); }, std::string("the ") + job + " job");
    }
  }

  void Show(const ScriptStep& step, const std::string& title) {
    if (!studio_.ShowPanel(title)) throw Error(step.where + " (" + step.action + "): no panel '" + title + "'");
    Frame();
    Frame();
  }

  HeadlessDriver& driver_;
  Studio& studio_;
};

}  // namespace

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
      p.WaitForStartedJobs(step);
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
      // the push runs on a worker: frames until its result is applied
      p.ClickWidget(step, "push.execute");
      p.WaitUntil(step, [&] { return !studio.state().executing_push(); }, "the push");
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
      p.WaitForStartedJobs(step);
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
      p.WaitForStartedJobs(step);
      p.CheckNoNewError(step, errors_before);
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
        p.WaitingFrame();
      }
      p.Frame();
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "show_panel") {
      p.Show(step, f["title"].get<std::string>());
    } else if (step.action == "pusher.select") {
      // the pusher panel loads what its view names (on a worker), then proposes
      p.Show(step, "Pusher");
      PusherView& v = studio.state().pusher;
      v.kind = f["kind"].get<std::string>();
      v.policy = f.value("policy", std::string());
      p.WaitUntil(step, [&] { return studio.state().pusher.status.find("loading") == std::string::npos &&
                                      !studio.jobs().busy("pusher"); }, "loading the pusher");
      if (!studio.state().pusher.loaded) throw Error(step.where + " (pusher.select): " + studio.state().pusher.status);
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "pusher.propose") {
      p.Show(step, "Pusher");
      p.ClickWidget(step, "pusher.propose");
      const StudioState& st = studio.state();
      p.WaitUntil(step, [&] { return st.pusher.loaded && st.pusher.proposals_version == st.scene_version &&
                                      !studio.jobs().busy("pusher"); }, "proposals");
      if (st.pusher.proposals.empty()) throw Error(step.where + " (pusher.propose): the pusher proposed nothing");
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "pusher.preview") {
      const int index = f["index"].get<int>();
      p.Show(step, "Pusher");
      p.ClickWidget(step, "pusher.proposal." + std::to_string(index));
      const StudioState& st = studio.state();
      p.WaitUntil(step, [&] { return st.pusher.preview.has_value() && st.pusher.selected == index; },
                  "the preview of proposal " + std::to_string(index));
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "pusher.apply") {
      p.Show(step, "Pusher");
      const int applied = studio.state().pusher.applied;
      p.ClickWidget(step, "pusher.apply");
      p.CheckNoNewError(step, errors_before);
      if (studio.state().pusher.applied != applied + 1) throw Error(step.where + " (pusher.apply): nothing was applied");
    } else if (step.action == "hybrid.start") {
      p.Show(step, "Hybrid");
      StudioState::HybridSettings& set = studio.state().hybrid_settings;
      set.pusher = f.value("pusher", set.pusher);
      set.budget_s = f.value("budget_s", set.budget_s);
      set.max_pushes = f.value("max_pushes", set.max_pushes);
      p.ClickWidget(step, "hybrid.start");
      p.WaitUntil(step, [&] { return !studio.jobs().busy("hybrid"); }, "the hybrid run's start");
      if (!studio.state().hybrid.started) throw Error(step.where + " (hybrid.start): " + studio.log().last_error());
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "hybrid.step") {
      p.Show(step, "Hybrid");
      const int count = f.value("count", 1);
      for (int k = 0; k < count; ++k) {
        if (studio.state().hybrid.done) break;
        p.ClickWidget(step, "hybrid.step");
        p.WaitUntil(step, [&] { return !studio.jobs().busy("hybrid"); }, "the hybrid step");
      }
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "hybrid.play") {
      p.Show(step, "Hybrid");
      p.ClickWidget(step, "hybrid.play");
      p.WaitUntil(step, [&] { return studio.state().hybrid.done && !studio.jobs().busy("hybrid"); }, "the hybrid run's end");
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "wait_idle") {
      p.WaitUntil(step, [&] { return studio.idle(); }, "idle (no background work)");
      p.CheckNoNewError(step, errors_before);
    } else if (step.action == "monitor.open") {
      p.Show(step, "Training");
      studio.state().metrics_path = f["path"].get<std::string>();
      p.Frame();
      p.WaitUntil(step, [&] { return !studio.jobs().busy("monitor"); }, "reading the metrics");
    } else if (step.action == "gamepad") {
      // a connected gamepad in this state for count frames (default 1), then none for a frame
      GamepadInput pad;
      pad.name = "scripted gamepad";
      if (f.contains("axes")) {
        for (int a = 0; a < gamepad::kNumAxes; ++a) pad.axes[a] = f["axes"][a].get<float>();
      }
      if (f.contains("pressed")) {
        for (const auto& b : f["pressed"]) pad.buttons[GamepadButtonFromName(b.get<std::string>())] = 1;
      }
      for (int k = 0; k < f.value("count", 1); ++k) {
        studio.state().gamepad = pad;
        p.Frame();
      }
      studio.state().gamepad.reset();
      p.Frame();
      p.CheckNoNewError(step, errors_before);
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
