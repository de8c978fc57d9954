#pragma once

#include <Eigen/Core>

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace pushtamp::app {

// print a result either as one json object on stdout (--json) or as human text
void PrintResult(bool as_json, const nlohmann::json& result, const std::function<void()>& print_human);

// the exit code a subcommand returns; thrown so CLI11 callbacks can end with a status
struct ExitStatus {
  int code = 0;
};

// the non-empty words of a comma-separated list, e.g. "solver,learned"
std::vector<std::string> ParseWordList(const std::string& text);

// parse a comma- or space-separated list of numbers, e.g. "0,0,0,-0.5,0,0.5,0"
std::vector<double> ParseNumberList(const std::string& text, const std::string& what);

// "X,Y": a generator's centre region in metres, both positive (throws Error naming the option)
Eigen::Vector2d ParseRegion(const std::string& text, const std::string& option);

}  // namespace pushtamp::app
