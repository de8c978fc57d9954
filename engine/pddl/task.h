#pragma once

// the grounded task: propositional facts, operators with conditional effects, stratified axioms.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/pddl/ast.h"

namespace pushtamp::pddl {

struct Fact {
  std::string name;  // "(on b1 b2)"
  std::string predicate;
  std::vector<std::string> args;
  bool derived = false;
};

// an effect that fires when its conditions hold in the state the operator is applied to
struct ConditionalEffect {
  std::vector<int> cond_pos, cond_neg;
  int fact = -1;
  bool add = true;
};

struct Operator {
  std::string name;  // "(pick b1 p2)", the ipc plan line
  std::string action;
  std::vector<std::string> args;  // the action's own parameters only
  std::vector<int> pre_pos, pre_neg;
  std::vector<int> adds, dels;  // unconditional; adds win over deletes of the same fact
  std::vector<ConditionalEffect> conditional;
  int cost = 1;
};

// head <- body_pos and not body_neg; evaluated layer by layer to a fixpoint
struct Axiom {
  int head = -1;
  std::vector<int> body_pos, body_neg;
  int layer = 0;
};

struct GroundingStatistics {
  int reachable_atoms = 0;
  int action_instances = 0;
  int axiom_instances = 0;
  double seconds = 0;
};

struct GroundingOptions {
  // bigger disjunctions in preconditions become auxiliary axioms instead of operator copies
  int max_dnf_size = 64;
};

class Task {
 public:
  std::string domain_name;
  std::string problem_name;
  std::vector<Fact> facts;
  std::vector<Operator> operators;
  std::vector<Axiom> axioms;
  int num_axiom_layers = 0;
  std::vector<int> initial_facts;  // true basic facts; derived ones follow from the axioms
  std::vector<int> goal_pos, goal_neg;
  bool goal_impossible = false;  // the goal needs a fact no operator can reach
  bool unit_cost = true;
  GroundingStatistics stats;

  // fact id by name "(on b1 b2)", or -1
  int FindFact(const std::string& name) const;
  // operator ids whose name is "(pick b1 p2)"; several when a disjunctive precondition was split
  std::vector<int> FindOperators(const std::string& name) const;
  void BuildIndex();

 private:
  std::unordered_map<std::string, int> fact_index_;
  std::unordered_multimap<std::string, int> op_index_;
};

// ground a parsed (or in-memory) domain and problem: relaxed reachability, static facts folded in,
// quantifiers and disjunctions compiled into operators and axioms. throws pushtamp::Error.
Task BuildTask(const Domain& domain, const Problem& problem, const GroundingOptions& options = {});

}  // namespace pushtamp::pddl
