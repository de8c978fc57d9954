#pragma once

// enforced hill-climbing (ff's search): from the best state so far, a breadth-first search over
// helpful (preferred) operators until a state with lower h appears, then jump there and start over.
// incomplete: when a breadth-first search runs dry (helpful operators first, then all operators), it
// gives up (gave_up() is true) or, with fallback, hands over to a complete lazy greedy search.
#include <memory>

#include "engine/pddl/search.h"

namespace pushtamp::pddl::internal {

std::unique_ptr<SearchEngine> MakeEnforcedHillClimbing(const Task& task, const SearchOptions& options,
                                                        bool fallback);

}  // namespace pushtamp::pddl::internal
