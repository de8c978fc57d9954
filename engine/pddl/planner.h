#pragma once

// one-call planning for callers that do not need to step: ground, search, return the plan.
#include <filesystem>
#include <string>
#include <vector>

#include "engine/pddl/ast.h"
#include "engine/pddl/search.h"
#include "engine/pddl/task.h"

namespace pushtamp::pddl {

struct PlanResult {
  SearchStatus status = SearchStatus::FAILED;
  std::vector<int> operators;      // ids into the task's operators
  std::vector<std::string> steps;  // "(pick b1 p2)"
  int cost = 0;
  SearchStatistics search;
  GroundingStatistics grounding;
  int num_facts = 0, num_operators = 0, num_axioms = 0;
  double total_seconds = 0;      // wall, parse (SolveFiles) + ground + search
  double total_cpu_seconds = 0;  // the same span in thread cpu time, when the limit is on that clock (else 0)
  bool solved() const { return status == SearchStatus::SOLVED; }
};

// ground then search; a time limit covers grounding and search, on the options' clock; the task is filled in when `task_out` is given (e.g. to validate the plan)
PlanResult Solve(const Domain& domain, const Problem& problem, const SearchOptions& options = {},
                 Task* task_out = nullptr);
PlanResult SolveFiles(const std::filesystem::path& domain, const std::filesystem::path& problem,
                      const SearchOptions& options = {}, Task* task_out = nullptr);

}  // namespace pushtamp::pddl
