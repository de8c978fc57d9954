#pragma once

// what the cli test files share: the built tool run as a user would run it

#include <string>

#include "tests/support/test_support.h"

namespace pushtamp::cli_tests {

struct CliRun {
  int code = 0;
  std::string out;  // stdout and stderr together
};

inline CliRun Cli(const std::string& args) {
  std::string command = PUSHTAMP_CLI;
  command += ' ';
  command += args;
  const auto run = testing_support::RunShell(command);
  return {run.exit_code(), run.output};
}

}  // namespace pushtamp::cli_tests
