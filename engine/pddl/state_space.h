#pragma once

// packed states, successor generation, operator application and stratified axiom evaluation.
#include <cstdint>
#include <vector>

#include "engine/pddl/task.h"

namespace pushtamp::pddl {

using PackedState = std::vector<uint64_t>;

class StateSpace {
 public:
  explicit StateSpace(const Task& task);

  const Task& task() const { return task_; }
  int words() const { return words_; }

  // the initial state with derived facts evaluated
  PackedState InitialState() const;
  // a state from true basic facts (derived facts are computed)
  PackedState MakeState(const std::vector<int>& true_basic_facts) const;

  static bool Holds(const uint64_t* s, int fact) { return (s[fact >> 6] >> (fact & 63)) & 1u; }
  bool IsApplicable(const uint64_t* s, int op) const;
  bool IsGoal(const uint64_t* s) const;
  // out = result of op in s, axioms re-evaluated; out may not alias s
  void Apply(const uint64_t* s, int op, uint64_t* out) const;
  // the two halves of Apply: the effects on basic facts (derived bits still those of s), then the
  // derived facts of out brought up to date, given the state s it came from
  void ApplyEffects(const uint64_t* s, int op, uint64_t* out) const;
  void UpdateAxioms(const uint64_t* s, uint64_t* out) const;
  void EvaluateAxioms(uint64_t* s) const;
  // bits of the basic (non-derived) facts
  const std::vector<uint64_t>& basic_mask() const { return basic_mask_; }
  void ApplicableOperators(const uint64_t* s, std::vector<int>& out) const;
  std::vector<int> TrueFacts(const uint64_t* s) const;

 private:
  static void Set(uint64_t* s, int f) { s[f >> 6] |= uint64_t{1} << (f & 63); }
  static void Clear(uint64_t* s, int f) { s[f >> 6] &= ~(uint64_t{1} << (f & 63)); }

  const Task& task_;
  int words_ = 0;
  std::vector<uint64_t> basic_mask_;  // bits of non-derived facts
  // successor generation: operators indexed by one positive precondition
  std::vector<std::vector<int>> ops_by_fact_;
  std::vector<int> ops_without_pre_;
  // axioms, flat for speed: rule r is rule_data_[rule_begin_[r]..]: head, pending (same-layer positive
  // conditions, counted at run time), #fixed pos, #fixed neg, fixed pos..., fixed neg...; rules of layer l
  // are [layer_begin_[l], layer_begin_[l+1])
  std::vector<int> rule_data_, rule_begin_, layer_begin_;
  std::vector<int> trigger_begin_, triggers_;  // derived fact -> rules with it as a same-layer condition
  mutable std::vector<int> counters_;
  mutable std::vector<int> queue_;
};

}  // namespace pushtamp::pddl
