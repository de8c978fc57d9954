#pragma once

// where the ipc benchmark sets are, and the guard for the tests that need them.
// the sets are not part of this repository: PUSHTAMP_IPC_DIR names their folder at run time,
// else ../shared/pddl-benchmarks beside the checkout. without them such a test does not run and
// says so loudly (ctest lists it as skipped); with CI set (CI=1 or CI=true) it fails instead.

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace pushtamp::testing_support {

inline std::filesystem::path IpcDir() {
  if (const char* env = std::getenv("PUSHTAMP_IPC_DIR"); env && *env) return env;
  return std::filesystem::path(PUSHTAMP_SHARED_DIR) / "pddl-benchmarks";
}

inline bool InCi() {
  const char* ci = std::getenv("CI");
  if (!ci) return false;
  const std::string v = ci;
  return v == "1" || v == "true" || v == "TRUE" || v == "True" || v == "yes";
}

// <ipc>/<domain>/<file>
inline std::filesystem::path IpcFile(const std::string& domain, const std::string& file) {
  return IpcDir() / domain / file;
}

inline bool HaveIpc() { return std::filesystem::is_directory(IpcDir() / "gripper"); }

}  // namespace pushtamp::testing_support

// first statement of a test (or a fixture's SetUp) that reads the ipc benchmark sets
#define PUSHTAMP_NEEDS_IPC()                                                                                  \
  do {                                                                                                        \
    if (!::pushtamp::testing_support::HaveIpc()) {                                                            \
      if (::pushtamp::testing_support::InCi()) {                                                              \
        FAIL() << "the ipc benchmark sets are missing at " << ::pushtamp::testing_support::IpcDir()           \
               << " and CI is set: data-dependent tests must run there (set PUSHTAMP_IPC_DIR)";               \
      }                                                                                                       \
      GTEST_SKIP() << "NOT RUN: needs the ipc benchmark sets at " << ::pushtamp::testing_support::IpcDir()    \
                   << " (set PUSHTAMP_IPC_DIR)";                                                              \
    }                                                                                                         \
  } while (0)
