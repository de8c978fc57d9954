#pragma once

// where the shared pddl benchmark files are, for the planner's test suites

#include <filesystem>
#include <string>

namespace pushtamp::pddl {

// ../shared/pddl-benchmarks/<domain>/<file>
inline std::filesystem::path Bench(const std::string& domain, const std::string& file) {
  return std::filesystem::path(PUSHTAMP_SHARED_DIR) / "pddl-benchmarks" / domain / file;
}

}  // namespace pushtamp::pddl
