#pragma once

// restarting lazy greedy search: lazy gbfs that starts over, with the task's operators in a new random
// order, whenever a run has gone restart_after_expansions expansions without a better h; each budget is
// restart_growth times the last. the operator order decides the ties of the open list and of the relaxed
// plan (so the preferred operators), so every run descends differently: a greedy search that walked into
// a big dead-end region (miconic-fulladl f28-1: a stop that strands a conflicting passenger) gets out by
// starting over instead of exhausting the region. the first run keeps the task's own order. a run that
// exhausts its open list proves the task unsolvable (lazy greedy with duplicate detection is complete),
// so FAILED stays sound; budgets grow without bound, so the search is complete in the limit.
#include <memory>

#include "engine/pddl/search.h"

namespace pushtamp::pddl::internal {

std::unique_ptr<SearchEngine> MakeRestartingSearch(const Task& task, const SearchOptions& options);

}  // namespace pushtamp::pddl::internal
