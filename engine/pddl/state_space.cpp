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
  // axiom rules grouped by layer, flattened
  std::vector<int> fact_layer(n, -1);
  for (const auto& ax : task.axioms) fact_layer[ax.head] = ax.layer;
  std::vector<std::vector<int>> by_layer(task.num_axiom_layers);
  for (size_t a = 0; a < task.axioms.size(); ++a) by_layer[task.axioms[a].layer].push_back(static_cast<int>(a));
  std::vector<std::vector<int>> triggers(n);
  layer_begin_.push_back(0);
  for (int l = 0; l < task.num_axiom_layers; ++l) {
    for (int a : by_layer[l]) {
      const Axiom& ax = task.axioms[a];
      int r = static_cast<int>(rule_begin_.size());
      rule_begin_.push_back(static_cast<int>(rule_data_.size()));
      std::vector<int> fixed_pos;
      int pending = 0;
      for (int f : ax.body_pos) {
        if (fact_layer[f] == l) {
          ++pending;
          triggers[f].push_back(r);
        } else {
          fixed_pos.push_back(f);
        }
      }
      rule_data_.push_back(ax.head);
      rule_data_.push_back(pending);
      rule_data_.push_back(static_cast<int>(fixed_pos.size()));
      rule_data_.push_back(static_cast<int>(ax.body_neg.size()));
      rule_data_.insert(rule_data_.end(), fixed_pos.begin(), fixed_pos.end());
      rule_data_.insert(rule_data_.end(), ax.body_neg.begin(), ax.body_neg.end());
    }
    layer_begin_.push_back(static_cast<int>(rule_begin_.size()));
  }
  trigger_begin_.push_back(0);
  for (int f = 0; f < n; ++f) {
    triggers_.insert(triggers_.end(), triggers[f].begin(), triggers[f].end());
    trigger_begin_.push_back(static_cast<int>(triggers_.size()));
  }
  counters_.resize(rule_begin_.size());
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
  ApplyEffects(s, o, out);
  UpdateAxioms(s, out);
}

void StateSpace::UpdateAxioms(const uint64_t* /*s*/, uint64_t* out) const {
  if (!task_.axioms.empty()) EvaluateAxioms(out);
}

void StateSpace::ApplyEffects(const uint64_t* s, int o, uint64_t* out) const {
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
}

void StateSpace::EvaluateAxioms(uint64_t* s) const {
  if (task_.axioms.empty()) return;
  for (int w = 0; w < words_; ++w) s[w] &= basic_mask_[w];
  const int* data = rule_data_.data();
  for (size_t l = 0; l + 1 < layer_begin_.size(); ++l) {
    queue_.clear();
    for (int r = layer_begin_[l]; r < layer_begin_[l + 1]; ++r) {
      const int* rule = data + rule_begin_[r];
      const int head = rule[0], pending = rule[1], npos = rule[2], nneg = rule[3];
      const int* cond = rule + 4;
      bool ok = true;
      for (int i = 0; i < npos && ok; ++i) ok = Holds(s, cond[i]);
      for (int i = npos; i < npos + nneg && ok; ++i) ok = !Holds(s, cond[i]);
      // a rule whose fixed part fails can never fire in this state: park its counter
      counters_[r] = ok ? pending : -1;
      if (ok && pending == 0 && !Holds(s, head)) {
        Set(s, head);
        queue_.push_back(head);
      }
    }
    for (size_t q = 0; q < queue_.size(); ++q) {
      const int f = queue_[q];
      for (int t = trigger_begin_[f]; t < trigger_begin_[f + 1]; ++t) {
        const int r = triggers_[t];
        if (counters_[r] <= 0) continue;
        if (--counters_[r] == 0) {
          const int head = data[rule_begin_[r]];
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
