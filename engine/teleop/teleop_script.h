#pragma once

// the scripts of `pushtamp teleop --script`: one json action per line (the actions of
// engine/record/action.h), blank lines and lines starting with # skipped. only the json is read
// here; record::ParseAction checks each action's fields.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pushtamp::teleop {

struct ScriptLine {
  int line = 0;  // 1-based line number in the file
  nlohmann::json action;
};

// every action of the script in file order; throws pushtamp::Error naming the file (and the line)
// for a missing file or a line that is not json
std::vector<ScriptLine> ReadScript(const std::string& path);

}  // namespace pushtamp::teleop
