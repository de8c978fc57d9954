#pragma once

// causal fact landmarks (zhu & givan: propagated through the relaxed planning graph from the initial
// state) and the landmark-count heuristic of lama. a fact is a landmark of p when every relaxed way
// to reach p reaches it first: lm(p) = {p} u intersection over achievers a of union of lm(q), q in
// pre(a). negative conditions are ignored (more achievers: fewer, still sound landmarks). orderings:
// l before l' (natural) when l in lm(l'); l greedy-necessary for l' when every achiever of l' needs l.
// the count along a path: landmarks not yet accepted, plus accepted ones false now that are goals or
// greedy-necessary for a landmark not yet accepted. a landmark is accepted when it holds in a state
// of the path and its natural predecessors were accepted before.
#include <cstdint>
#include <vector>

#include "engine/pddl/task.h"

namespace pushtamp::pddl {

class LandmarkGraph {
 public:
  // landmarks of the task's goal from the given state (true facts, derived ones included)
  LandmarkGraph(const Task& task, const std::vector<int>& initial_true_facts);

  int size() const { return static_cast<int>(facts_.size()); }
  const std::vector<int>& facts() const { return facts_; }        // landmark index -> fact
  int IndexOf(int fact) const { return index_[fact]; }            // fact -> landmark index, or -1
  const std::vector<int>& natural_predecessors(int l) const { return before_[l]; }
  const std::vector<int>& greedy_necessary_successors(int l) const { return gn_after_[l]; }
  bool is_goal(int l) const { return goal_[l] != 0; }
  // words of an accepted set (one bit per landmark)
  int words() const { return words_; }

  // accepted set of the initial state / of a successor from its parent's accepted set
  void AcceptInitial(const uint64_t* state, uint64_t* accepted) const;
  void Accept(const uint64_t* parent_accepted, const uint64_t* state, uint64_t* accepted) const;
  // the landmark count of a state with its accepted set
  int Count(const uint64_t* state, const uint64_t* accepted) const;
  // does the operator add a landmark not yet accepted (unconditional adds only)
  bool AddsUnaccepted(int op, const uint64_t* accepted) const;

 private:
  static bool Bit(const uint64_t* s, int i) { return (s[i >> 6] >> (i & 63)) & 1u; }
  const Task& task_;
  std::vector<int> facts_, index_;
  std::vector<std::vector<int>> before_, gn_after_;
  std::vector<char> goal_;
  int words_ = 1;
};

}  // namespace pushtamp::pddl
