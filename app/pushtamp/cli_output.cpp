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

std::vector<std::string> ParseWordList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string w;
  while (std::getline(s, w, ',')) {
    if (!w.empty()) out.push_back(w);
  }
  return out;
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

Eigen::Vector2d ParseRegion(const std::string& text, const std::string& option) {
  const std::vector<double> r = ParseNumberList(text, option);
  if (r.size() != 2 || r[0] <= 0 || r[1] <= 0) throw Error(option + ": expected two positive sizes X,Y in metres");
  return {r[0], r[1]};
}

}  // namespace pushtamp::app
