#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pushtamp::ui {

class HeadlessDriver;
class Studio;

// one scripted step: {"do": "<action>", ...fields}; see docs/studio.md for every action
struct ScriptStep {
  std::string action;
  nlohmann::json fields;
  std::string where;  // "ui.json: steps[3]" for error messages
};

struct Script {
  std::string source;
  std::vector<ScriptStep> steps;
};

// parses and checks a script: known actions, their fields and types. errors name the file
// and the step, e.g. "ui.json: field 'steps[2].do': unknown action 'klick'"
Script ParseScript(const nlohmann::json& json, const std::string& source);
Script LoadScript(const std::filesystem::path& path);

struct ScriptResult {
  int frames = 0;
  std::vector<std::string> screenshots;  // files written by "screenshot" steps
};

// plays a script through the driver's mouse and keyboard into the studio. throws
// pushtamp::Error naming the step on an unknown or disabled widget, a cell outside the grid,
// or an action that logged an error (a missing scene file, a failed push)
ScriptResult RunScript(const Script& script, HeadlessDriver& driver, Studio& studio);

// writes the driver's last frame as a png; throws naming the file
void WriteScreenshot(const HeadlessDriver& driver, const std::filesystem::path& path);

}  // namespace pushtamp::ui
