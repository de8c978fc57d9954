#pragma once

// unsolvability proofs by projection: the task is projected onto a small set of basic facts (a
// pattern), every other fact is unknown, and the projected state space is searched exhaustively. derived
// facts get lower and upper bounds (three-valued stratified evaluation), a precondition or effect
// condition that may hold counts as holding, and an effect whose condition is unknown branches. every
// real plan maps to a path of the projection, so a projection that never reaches a state where the goal
// may hold proves the task unsolvable. patterns grow from goal facts backwards over their achievers
// (a causal-graph neighbourhood); single goal facts are tried first, then pairs that share an operator.
#include <cstddef>
#include <vector>

#include "engine/pddl/task.h"

namespace pushtamp::pddl {

struct ProjectionOptions {
  int max_pattern_facts = 96;          // a goal fact's neighbourhood stops growing here
  size_t max_abstract_states = 20000;  // per pattern; a bigger projection is abandoned (no proof)
  int max_unknown_effects = 8;         // branching on more unknown conditional effects abandons it
  double time_budget_s = 2.0;          // thread cpu seconds for all patterns together
  bool refine = true;                  // tasks with axioms: counterexample-guided patterns after the others
  int max_goal_flaws = 1;              // per goal fact: goal flaws (other goals unreached) it may grow by
  double refine_budget_s = 0.5;        // thread cpu seconds for those, within time_budget_s
};

struct UnsolvabilityProof {
  bool proved = false;
  std::vector<int> pattern;    // the facts of the projection that proved it
  size_t abstract_states = 0;  // its reachable states
  int patterns_tried = 0;
  int refinements = 0;      // patterns grown from a flaw of an abstract plan
  bool found_plan = false;  // an abstract plan was a plan of the task: it is solvable, no proof exists
  double seconds = 0;  // thread cpu
};

// sound: proved == true only when the task has no plan. the converse does not hold
UnsolvabilityProof ProveUnsolvableByProjection(const Task& task, const ProjectionOptions& options = {});

}  // namespace pushtamp::pddl
