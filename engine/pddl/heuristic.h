#pragma once

// delete-relaxation heuristics h_max, h_add and h_FF over the grounded task, with the relaxed plan
// and preferred operators. negative conditions are relaxed through "fact is false" propositions:
// reached when false in the state or when an operator deletes the fact; negated derived facts get
// negated axiom rules where these stay small, else they count as reachable (an over-approximation).
#include <climits>
#include <cstdint>
#include <vector>

#include "engine/pddl/task.h"

namespace pushtamp::pddl {

enum class HeuristicKind { kFF, kAdd, kMax };

class RelaxedHeuristic {
 public:
  static constexpr int kDeadEnd = -1;

  RelaxedHeuristic(const Task& task, HeuristicKind kind);

  // h of a packed state (derived facts already evaluated), or kDeadEnd
  int Evaluate(const uint64_t* state);
  HeuristicKind kind() const { return kind_; }
  // operators of the last relaxed plan (h_FF and h_add; h_max extracts one too, for display)
  const std::vector<int>& relaxed_plan() const { return plan_; }
  // relaxed-plan operators whose preconditions hold in the last evaluated state (relaxed check)
  const std::vector<int>& preferred() const { return preferred_; }
  int num_propositions() const { return static_cast<int>(cost_.size()); }
  int num_relaxed_operators() const { return static_cast<int>(base_cost_.size()); }

 private:
  void Build();
  int NegProp(int fact);
  void Explore(const uint64_t* state);
  void ExtractPlan();

  const Task& task_;
  HeuristicKind kind_;
  bool unit_ = true;
  int num_facts_ = 0;
  std::vector<int> neg_prop_;     // fact -> "fact is false" proposition, or -1
  std::vector<int> neg_fact_;     // proposition - num_facts -> fact
  // relaxed operators in flat arrays
  std::vector<int> base_cost_, op_of_, num_pre_;
  std::vector<int> pre_begin_, pre_;
  std::vector<int> eff_begin_, eff_;
  std::vector<int> pre_of_begin_, pre_of_;  // proposition -> relaxed operators
  std::vector<int> goal_;
  std::vector<char> is_goal_;
  std::vector<int> no_pre_;
  bool goal_impossible_ = false;
  // per-evaluation scratch
  std::vector<int> cost_, supporter_, counter_, acc_;
  std::vector<std::vector<int>> buckets_;
  std::vector<std::pair<int, int>> heap_;
  std::vector<int> plan_, preferred_, stack_;
  std::vector<uint32_t> prop_mark_, op_mark_, rop_mark_;
  uint32_t stamp_ = 0;
};

}  // namespace pushtamp::pddl
