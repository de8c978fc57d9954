#pragma once

// the json object a --json command printed, out of output that other text may surround: under
// mpirun the ranks' stderr (a progress bar, "[####...]", redrawn with \r) and openmpi's own
// "[host:pid] ..." lines arrive in any order with rank 0's stdout

#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pushtamp::testing_support {

// the first json object that ends a line (from a '{' of that line to its end); a test failure
// and null when there is none
inline nlohmann::json JsonLineOf(std::string output) {
  for (char& c : output) {
    if (c == '\r') c = '\n';
  }
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    for (size_t at = line.find('{'); at != std::string::npos; at = line.find('{', at + 1)) {
      const nlohmann::json j = nlohmann::json::parse(line.substr(at), nullptr, /*allow_exceptions=*/false);
      if (j.is_object()) return j;
    }
  }
  ADD_FAILURE() << "no line of the output is a json object:\n" << output;
  return nullptr;
}

}  // namespace pushtamp::testing_support
