#include "engine/teleop/teleop_script.h"

#include <fstream>

#include "engine/common/error.h"

namespace pushtamp::teleop {

std::vector<ScriptLine> ReadScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "cannot open the script");
  std::vector<ScriptLine> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos || line[start] == '#') continue;
    try {
      out.push_back({n, nlohmann::json::parse(line)});
    } catch (const nlohmann::json::exception& e) {
      // a syntax error, and also a number beyond double's range (out_of_range)
      throw FileError(path, std::string("not a json action: ") + e.what(), n);
    }
  }
  return out;
}

}  // namespace pushtamp::teleop
