#pragma once

// where the ipc pddl benchmark files are, for the planner's test suites; every test that reads
// them starts with PUSHTAMP_NEEDS_IPC() (tests/support/ipc_data.h)

#include <filesystem>
#include <string>

#include "tests/support/ipc_data.h"

namespace pushtamp::pddl {

// <PUSHTAMP_IPC_DIR or ../shared/pddl-benchmarks>/<domain>/<file>
inline std::filesystem::path Bench(const std::string& domain, const std::string& file) {
  return testing_support::IpcFile(domain, file);
}

// a task written for the unit tests under tests/pddl/tasks/
inline std::filesystem::path TestTask(const std::string& file) {
  return std::filesystem::path(PUSHTAMP_TEST_DATA_DIR) / "tasks" / file;
}

}  // namespace pushtamp::pddl
