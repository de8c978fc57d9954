#include "engine/pddl/state_space.h"

#include <algorithm>

namespace pushtamp::pddl {

StateSpace::StateSpace(const Task& task) : task_(task) {
  int n = static_cast<int>(task.facts.size());
  words_ = std::max(1, (n + 63) / 64);
  basic_mask_.assign(words_, 0);
  for (int f = 0; f < n; ++f)
    if (!task.facts[f].derived) Set(basic_mask_.data(), f);
  ops_by_fact_.resize(n);
  for (size_t o = 0; o < task.operators.size(); ++o) {
    const auto& op = task.operators[o];
    if (op.pre_pos.empty()) {
      ops_without_pre_.push_back(static_cast<int>(o));
    } else {
      ops_by_fact_[op.pre_pos.front()].push_back(static_cast<int>(o));
    }
  }
  // axiom layers
  std::vector<int> fact_layer(n, -1);
  for (const auto& ax : task.axioms) fact_layer[ax.head] = ax.layer;
  layers_.resize(task.num_axiom_layers);
  triggers_.resize(n);
  layer_offset_.assign(task.num_axiom_layers + 1, 0);
  for (const auto& ax : task.axioms) {
    AxiomRule r{ax.head, 0, {}, ax.body_neg};
    for (int f : ax.body_pos) {
      if (fact_layer[f] == ax.layer) {
        ++r.pending;
        triggers_[f].push_back({ax.layer, static_cast<int>(layers_[ax.layer].size())});
      } else {
        r.fixed_pos.push_back(f);
      }
    }
    layers_[ax.layer].push_back(std::move(r));
  }
  size_t total = 0;
  for (size_t l = 0; l < layers_.size(); ++l) total = std::max(total, layers_[l].size());
  counters_.resize(total);
}

PackedState StateSpace::MakeState(const std::vector<int>& true_basic_facts) const {
  PackedState s(words_, 0);
  for (int f : true_basic_facts) Set(s.data(), f);
  EvaluateAxioms(s.data());
  return s;
}

PackedState StateSpace::InitialState() const { return MakeState(task_.initial_facts); }

bool StateSpace::IsApplicable(const uint64_t* s, int o) const {
  const auto& op = task_.operators[o];
  for (int f : op.pre_pos)
    if (!Holds(s, f)) return false;
  for (int f : op.pre_neg)
    if (Holds(s, f)) return false;
  return true;
}

bool StateSpace::IsGoal(const uint64_t* s) const {
  if (task_.goal_impossible) return false;
  for (int f : task_.goal_pos)
    if (!Holds(s, f)) return false;
  for (int f : task_.goal_neg)
    if (Holds(s, f)) return false;
  return true;
}

void StateSpace::Apply(const uint64_t* s, int o, uint64_t* out) const {
  const auto& op = task_.operators[o];
  std::copy(s, s + words_, out);
  // conditions are read in s; deletes first so that adds win
  if (!op.conditional.empty()) {
    auto fires = [&](const ConditionalEffect& ce) {
      for (int f : ce.cond_pos)
        if (!Holds(s, f)) return false;
      for (int f : ce.cond_neg)
        if (Holds(s, f)) return false;
      return true;
    };
    for (int f : op.dels) Clear(out, f);
    for (const auto& ce : op.conditional)
      if (!ce.add && fires(ce)) Clear(out, ce.fact);
    for (int f : op.adds) Set(out, f);
    for (const auto& ce : op.conditional)
      if (ce.add && fires(ce)) Set(out, ce.fact);
  } else {
    for (int f : op.dels) Clear(out, f);
    for (int f : op.adds) Set(out, f);
  }
  if (!task_.axioms.empty()) EvaluateAxioms(out);
}

void StateSpace::EvaluateAxioms(uint64_t* s) const {
  if (task_.axioms.empty()) return;
  for (int w = 0; w < words_; ++w) s[w] &= basic_mask_[w];
  for (size_t l = 0; l < layers_.size(); ++l) {
    const auto& rules = layers_[l];
    queue_.clear();
    for (size_t r = 0; r < rules.size(); ++r) {
      const AxiomRule& rule = rules[r];
      bool ok = true;
      for (int f : rule.fixed_pos)
        if (!Holds(s, f)) {
          ok = false;
          break;
        }
      if (ok)
        for (int f : rule.fixed_neg)
          if (Holds(s, f)) {
            ok = false;
            break;
          }
      // a rule whose fixed part fails can never fire: park its counter out of reach
      counters_[r] = ok ? rule.pending : -1;
      if (ok && rule.pending == 0 && !Holds(s, rule.head)) {
        Set(s, rule.head);
        queue_.push_back(rule.head);
      }
    }
    for (size_t q = 0; q < queue_.size(); ++q) {
      for (auto [layer, r] : triggers_[queue_[q]]) {
        if (static_cast<size_t>(layer) != l || counters_[r] <= 0) continue;
        if (--counters_[r] == 0) {
          int head = rules[r].head;
          if (!Holds(s, head)) {
            Set(s, head);
            queue_.push_back(head);
          }
        }
      }
    }
  }
}

void StateSpace::ApplicableOperators(const uint64_t* s, std::vector<int>& out) const {
  out.clear();
  for (int o : ops_without_pre_)
    if (IsApplicable(s, o)) out.push_back(o);
  for (int w = 0; w < words_; ++w) {
    uint64_t bits = s[w];
    while (bits) {
      int f = w * 64 + __builtin_ctzll(bits);
      bits &= bits - 1;
      for (int o : ops_by_fact_[f])
        if (IsApplicable(s, o)) out.push_back(o);
    }
  }
}

std::vector<int> StateSpace::TrueFacts(const uint64_t* s) const {
  std::vector<int> out;
  for (int f = 0; f < static_cast<int>(task_.facts.size()); ++f)
    if (Holds(s, f)) out.push_back(f);
  return out;
}

}  // namespace pushtamp::pddl
