#pragma once

// plans: ipc text output, parsing plan files, and a validator that replays a plan on the task.
#include <string>
#include <vector>

#include "engine/pddl/task.h"

namespace pushtamp::pddl {

// one "(action arg ...)" line per step, then "; cost = N (unit cost|general cost)"
std::string FormatPlan(const Task& task, const std::vector<int>& plan);

// the steps of an ipc plan text, lowercased and with single spaces: "(pick b1 p2)";
// comments (';') and blank lines are skipped; "0: (a b) [1]" timestamps and durations are tolerated
std::vector<std::string> ParsePlanText(const std::string& text);

struct ValidationResult {
  bool valid = false;
  int failed_step = -1;  // 0-based step that failed; plan.size() when the goal does not hold
  std::string message;   // names the step and the first failing precondition or goal fact
  int cost = 0;
};

// replay operator ids from the initial state: every step applicable, goal at the end
ValidationResult ValidatePlan(const Task& task, const std::vector<int>& plan);
// the same for step names; a name that several operators share is applicable if any of them is
ValidationResult ValidatePlan(const Task& task, const std::vector<std::string>& steps);

}  // namespace pushtamp::pddl

namespace pushtamp::pddl {

// an independent check that shares nothing with grounding: replays IPC steps on the lifted domain,
// evaluating quantifiers over the objects and derived predicates by stratified naive fixpoint.
// slow (it enumerates every derived atom each step); meant for tests and small tasks.
ValidationResult ValidatePlanLifted(const Domain& domain, const Problem& problem, const std::vector<std::string>& steps);

}  // namespace pushtamp::pddl
