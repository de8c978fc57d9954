// the headless script's parser, apart from the player (script.cpp) so that it builds without gl
// (and is fuzzed, tests/fuzz/fuzz_script.cpp)
#include <map>
#include <string>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "ui/gamepad.h"
#include "ui/keys.h"
#include "ui/script.h"

namespace pushtamp::ui {

namespace {

// the fields each action takes: name -> required?
const std::map<std::string, std::map<std::string, bool>>& Actions() {
  static const std::map<std::string, std::map<std::string, bool>> actions = {
      {"load_scene", {{"path", true}}},
      {"save_scene", {{"path", true}}},
      {"generate", {{"generator", false}, {"blocks", false}, {"seed", false}}},
      {"click", {{"widget", true}, {"at", false}, {"button", false}, {"shift", false}, {"timeout_s", false}}},
      {"click_cell", {{"cell", true}}},
      {"execute_push", {{"timeout_s", false}}},
      {"undo_push", {}},
      {"step_plan", {{"count", false}}},
      {"key", {{"key", true}, {"timeout_s", false}}},
      {"drag", {{"widget", true}, {"from", true}, {"to", true}, {"button", false}, {"timeout_s", false}}},
      {"wheel", {{"widget", true}, {"delta", true}}},
      {"hover", {{"widget", true}, {"at", false}}},
      {"wait_plan", {{"timeout_s", false}}},
      {"frames", {{"count", true}}},
      {"screenshot", {{"path", true}}},
      {"show_panel", {{"title", true}}},
      {"pusher.select", {{"kind", true}, {"policy", false}, {"timeout_s", false}}},
      {"pusher.propose", {{"timeout_s", false}}},
      {"pusher.preview", {{"index", true}, {"timeout_s", false}}},
      {"pusher.apply", {}},
      {"hybrid.start", {{"pusher", false}, {"budget_s", false}, {"max_pushes", false}, {"timeout_s", false}}},
      {"hybrid.step", {{"count", false}, {"timeout_s", false}}},
      {"hybrid.play", {{"timeout_s", false}}},
      {"wait_idle", {{"timeout_s", false}}},
      {"monitor.open", {{"path", true}}},
      {"gamepad", {{"axes", false}, {"pressed", false}, {"count", false}}},
  };
  return actions;
}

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
    for (const char* key : {"path", "widget", "generator", "key", "button", "title", "kind", "policy", "pusher"}) {
      if (steps[i].contains(key)) r.String(key);
    }
    if (steps[i].contains("button")) {
      const std::string b = steps[i]["button"];
      if (b != "left" && b != "right" && b != "middle") {
        throw FieldError(source, r.Child("button"), "expected \"left\", \"right\" or \"middle\"");
      }
    }
    if (steps[i].contains("kind")) {
      const std::string k = steps[i]["kind"];
      if (k != "learned" && k != "heuristic" && k != "random") {
        throw FieldError(source, r.Child("kind"), "expected \"learned\", \"heuristic\" or \"random\"");
      }
    }
    if (steps[i].contains("pusher")) {
      const std::string k = steps[i]["pusher"];
      if (k != "learned" && k != "heuristic" && k != "random" && k != "none") {
        throw FieldError(source, r.Child("pusher"), "expected \"learned\", \"heuristic\", \"random\" or \"none\"");
      }
    }
    if (steps[i].contains("budget_s")) r.Positive("budget_s");
    for (const char* key : {"blocks", "seed", "count", "index", "max_pushes"}) {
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
    if (steps[i].contains("axes")) {
      const Eigen::VectorXd v = r.Numbers("axes", gamepad::kNumAxes);
      if (v.minCoeff() < -1.0 || v.maxCoeff() > 1.0) {
        throw FieldError(source, r.Child("axes"), "expected 6 axes (left x, left y, right x, right y, left "
                                                  "trigger, right trigger), each in [-1, 1]");
      }
    }
    if (steps[i].contains("pressed")) {
      const nlohmann::json& pressed = steps[i]["pressed"];
      if (!pressed.is_array()) throw FieldError(source, r.Child("pressed"), "expected an array of button names");
      for (const auto& b : pressed) {
        if (!b.is_string() || GamepadButtonFromName(b.get<std::string>()) < 0) {
          throw FieldError(source, r.Child("pressed"), "unknown gamepad button " + b.dump() +
                                                           " (a, b, x, y, lb, rb, back, start, guide, left_thumb, "
                                                           "right_thumb, dpad_up, dpad_right, dpad_down, dpad_left)");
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

}  // namespace pushtamp::ui
