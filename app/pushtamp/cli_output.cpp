#include "app/pushtamp/cli_output.h"

#include <iostream>
#include <sstream>

#include "engine/common/error.h"

namespace pushtamp::app {

void PrintResult(bool as_json, const nlohmann::json& result, const std::function<void()>& print_human) {
  if (as_json) {
    std::cout << result.dump() << "\n";
  } else {
    print_human();
  }
}

std::vector<double> ParseNumberList(const std::string& text, const std::string& what) {
  std::string cleaned = text;
  for (char& c : cleaned) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(cleaned);
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    try {
      size_t used = 0;
      values.push_back(std::stod(token, &used));
      if (used != token.size()) throw std::invalid_argument(token);
    } catch (const std::exception&) {
      throw Error(what + ": '" + token + "' is not a number");
    }
  }
  return values;
}

}  // namespace pushtamp::app
