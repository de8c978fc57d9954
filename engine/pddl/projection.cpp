#include "engine/pddl/projection.h"

#include <algorithm>
#include <functional>

#include "engine/pddl/search.h"

namespace pushtamp::pddl {

namespace internal {

namespace {

bool Bit(const std::vector<uint64_t>& v, int f) { return (v[f >> 6] >> (f & 63)) & 1u; }
void SetBit(std::vector<uint64_t>& v, int f) { v[f >> 6] |= uint64_t{1} << (f & 63); }
void ClearBit(std::vector<uint64_t>& v, int f) { v[f >> 6] &= ~(uint64_t{1} << (f & 63)); }

// the projection of one task onto one pattern, searched exhaustively
class Projection {
 public:
  enum class Result { kGoalReachable, kUnreachable, kTooBig };

  Projection(const Task& task, const ProjectionOptions& options) : task_(task), options_(options) {
    words_ = std::max<size_t>(1, (task.facts.size() + 63) / 64);
    basic_.assign(words_, 0);
    for (size_t f = 0; f < task.facts.size(); ++f)
      if (!task.facts[f].derived) SetBit(basic_, static_cast<int>(f));
    // axioms by layer, and whether a layer has positive recursion (then it iterates to a fixpoint)
    by_layer_.resize(task.num_axiom_layers);
    std::vector<int> layer_of(task.facts.size(), -1);
    for (const Axiom& a : task.axioms) layer_of[a.head] = a.layer;
    recursive_.assign(task.num_axiom_layers, 0);
    for (size_t a = 0; a < task.axioms.size(); ++a) {
      const Axiom& ax = task.axioms[a];
      by_layer_[ax.layer].push_back(static_cast<int>(a));
      for (int f : ax.body_pos)
        if (layer_of[f] == ax.layer) recursive_[ax.layer] = 1;
    }
  }

  Result Search(const std::vector<int>& pattern, size_t* states, const std::function<bool()>& out_of_time) {
    mask_.assign(words_, 0);
    for (int f : pattern) SetBit(mask_, f);
    relevant_.clear();
    for (size_t o = 0; o < task_.operators.size(); ++o) {
      const Operator& op = task_.operators[o];
      bool touches = false;
      for (int f : op.adds) touches = touches || Bit(mask_, f);
      for (int f : op.dels) touches = touches || Bit(mask_, f);
      for (const auto& ce : op.conditional) touches = touches || Bit(mask_, ce.fact);
      if (touches) relevant_.push_back(static_cast<int>(o));
    }
    StateRegistry seen(static_cast<int>(words_));
    std::vector<uint64_t> s(words_, 0), t(words_, 0);
    for (int f : task_.initial_facts)
      if (Bit(mask_, f)) SetBit(s, f);
    seen.Insert(s.data(), nullptr);
    std::vector<int> unknown;
    for (size_t next = 0; next < seen.size(); ++next) {
      if ((next & 255) == 255 && out_of_time()) return Result::kTooBig;
      s.assign(seen.Get(static_cast<int>(next)), seen.Get(static_cast<int>(next)) + words_);
      Bounds(s);
      if (GoalPossible()) return Result::kGoalReachable;
      for (int o : relevant_) {
        const Operator& op = task_.operators[o];
        if (!Possible(op.pre_pos, op.pre_neg)) continue;
        unknown.clear();
        for (size_t c = 0; c < op.conditional.size(); ++c) {
          const auto& ce = op.conditional[c];
          if (!Bit(mask_, ce.fact) || !Possible(ce.cond_pos, ce.cond_neg)) continue;
          if (!Certain(ce.cond_pos, ce.cond_neg)) unknown.push_back(static_cast<int>(c));
        }
        if (static_cast<int>(unknown.size()) > options_.max_unknown_effects) return Result::kTooBig;
        // one successor per choice of which unknown effects fire; deletes first so that adds win
        for (uint32_t choice = 0; choice < (1u << unknown.size()); ++choice) {
          auto fires = [&](size_t c) {
            const auto& ce = op.conditional[c];
            if (!Bit(mask_, ce.fact) || !Possible(ce.cond_pos, ce.cond_neg)) return false;
            auto it = std::find(unknown.begin(), unknown.end(), static_cast<int>(c));
            if (it == unknown.end()) return true;
            return ((choice >> (it - unknown.begin())) & 1u) != 0;
          };
          t = s;
          for (int f : op.dels)
            if (Bit(mask_, f)) ClearBit(t, f);
          for (size_t c = 0; c < op.conditional.size(); ++c)
            if (!op.conditional[c].add && fires(c)) ClearBit(t, op.conditional[c].fact);
          for (int f : op.adds)
            if (Bit(mask_, f)) SetBit(t, f);
          for (size_t c = 0; c < op.conditional.size(); ++c)
            if (op.conditional[c].add && fires(c)) SetBit(t, op.conditional[c].fact);
          seen.Insert(t.data(), nullptr);
          if (seen.size() > options_.max_abstract_states) return Result::kTooBig;
        }
      }
      if (states) *states = seen.size();
    }
    if (states) *states = seen.size();
    return Result::kUnreachable;
  }

 private:
  // lower_ and upper_ bounds of every fact over all states that agree with s on the pattern
  void Bounds(const std::vector<uint64_t>& s) {
    lower_ = s;
    upper_.assign(words_, 0);
    for (size_t w = 0; w < words_; ++w) upper_[w] = (s[w] | ~mask_[w]) & basic_[w];
    for (size_t l = 0; l < by_layer_.size(); ++l) {
      Fixpoint(l, lower_, lower_, upper_);
      Fixpoint(l, upper_, upper_, lower_);
    }
  }
  // rules of layer l fire into `out` when their positive body is in `pos` and no negative body fact is in
  // `neg` (lower bound: pos = lower, neg = upper; upper bound: pos = upper, neg = lower)
  void Fixpoint(size_t l, std::vector<uint64_t>& out, const std::vector<uint64_t>& pos,
                const std::vector<uint64_t>& neg) {
    bool changed = true;
    while (changed) {
      changed = false;
      for (int a : by_layer_[l]) {
        const Axiom& ax = task_.axioms[a];
        if (Bit(out, ax.head)) continue;
        bool ok = true;
        for (size_t i = 0; i < ax.body_pos.size() && ok; ++i) ok = Bit(pos, ax.body_pos[i]);
        for (size_t i = 0; i < ax.body_neg.size() && ok; ++i) ok = !Bit(neg, ax.body_neg[i]);
        if (ok) {
          SetBit(out, ax.head);
          changed = true;
        }
      }
      if (!recursive_[l]) break;
    }
  }
  bool Possible(const std::vector<int>& pos, const std::vector<int>& neg) const {
    for (int f : pos)
      if (!Bit(upper_, f)) return false;
    for (int f : neg)
      if (Bit(lower_, f)) return false;
    return true;
  }
  bool Certain(const std::vector<int>& pos, const std::vector<int>& neg) const {
    for (int f : pos)
      if (!Bit(lower_, f)) return false;
    for (int f : neg)
      if (Bit(upper_, f)) return false;
    return true;
  }
  bool GoalPossible() const { return Possible(task_.goal_pos, task_.goal_neg); }

  const Task& task_;
  const ProjectionOptions& options_;
  size_t words_ = 1;
  std::vector<uint64_t> basic_, mask_, lower_, upper_;
  std::vector<std::vector<int>> by_layer_;
  std::vector<char> recursive_;
  std::vector<int> relevant_;
};

// basic facts the goal depends on, through the axioms of derived goal facts
std::vector<int> GoalSeeds(const Task& task) {
  std::vector<std::vector<int>> rules_of(task.facts.size());
  for (size_t a = 0; a < task.axioms.size(); ++a) rules_of[task.axioms[a].head].push_back(static_cast<int>(a));
  std::vector<char> seen(task.facts.size(), 0);
  std::vector<int> work, seeds;
  auto visit = [&](int f) {
    if (!seen[f]) {
      seen[f] = 1;
      work.push_back(f);
    }
  };
  for (int f : task.goal_pos) visit(f);
  for (int f : task.goal_neg) visit(f);
  for (size_t i = 0; i < work.size(); ++i) {
    const int f = work[i];
    if (!task.facts[f].derived) {
      seeds.push_back(f);
      continue;
    }
    for (int a : rules_of[f]) {
      for (int g : task.axioms[a].body_pos) visit(g);
      for (int g : task.axioms[a].body_neg) visit(g);
    }
  }
  return seeds;
}

// the seed and, backwards, the basic facts that the operators changing a fact need. an action whose
// disjunctive precondition was split into several operators contributes only the facts every copy
// needs (the disjuncts would pull in unrelated objects)
std::vector<int> Neighbourhood(const Task& task, const std::vector<std::vector<int>>& changers, int seed,
                               int max_facts) {
  std::vector<int> out{seed};
  std::vector<char> in(task.facts.size(), 0);
  in[seed] = 1;
  auto needs = [&](int o, int f) {
    const Operator& op = task.operators[o];
    std::vector<int> v;
    for (int g : op.pre_pos) v.push_back(g);
    for (int g : op.pre_neg) v.push_back(g);
    for (const auto& ce : op.conditional) {
      if (ce.fact != f) continue;
      v.insert(v.end(), ce.cond_pos.begin(), ce.cond_pos.end());
      v.insert(v.end(), ce.cond_neg.begin(), ce.cond_neg.end());
    }
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  for (size_t i = 0; i < out.size(); ++i) {
    const int f = out[i];
    // changers of f grouped by name (copies of one action instance are adjacent in the task)
    std::vector<int> ops = changers[f];
    std::stable_sort(ops.begin(), ops.end(),
                     [&](int a, int b) { return task.operators[a].name < task.operators[b].name; });
    for (size_t k = 0; k < ops.size();) {
      std::vector<int> common = needs(ops[k], f);
      size_t e = k + 1;
      for (; e < ops.size() && task.operators[ops[e]].name == task.operators[ops[k]].name; ++e) {
        std::vector<int> v = needs(ops[e], f), both;
        std::set_intersection(common.begin(), common.end(), v.begin(), v.end(), std::back_inserter(both));
        common = std::move(both);
      }
      for (int g : common)
        if (!in[g] && !task.facts[g].derived && static_cast<int>(out.size()) < max_facts) {
          in[g] = 1;
          out.push_back(g);
        }
      k = e;
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

}  // namespace internal

UnsolvabilityProof ProveUnsolvableByProjection(const Task& task, const ProjectionOptions& options) {
  using internal::Projection;
  UnsolvabilityProof proof;
  const double t0 = ThreadCpuSeconds();
  if (task.goal_impossible) {
    proof.proved = true;
    return proof;
  }
  // operators that change each fact
  std::vector<std::vector<int>> changers(task.facts.size());
  for (size_t o = 0; o < task.operators.size(); ++o) {
    const Operator& op = task.operators[o];
    for (int f : op.adds) changers[f].push_back(static_cast<int>(o));
    for (int f : op.dels) changers[f].push_back(static_cast<int>(o));
    for (const auto& ce : op.conditional) changers[ce.fact].push_back(static_cast<int>(o));
  }
  for (auto& c : changers) c.erase(std::unique(c.begin(), c.end()), c.end());
  const std::vector<int> seeds = internal::GoalSeeds(task);
  std::vector<std::vector<int>> hoods;
  for (int g : seeds) hoods.push_back(internal::Neighbourhood(task, changers, g, options.max_pattern_facts));

  Projection projection(task, options);
  std::function<bool()> out_of_time = [&] { return ThreadCpuSeconds() - t0 > options.time_budget_s; };
  auto attempt = [&](const std::vector<int>& pattern) {
    ++proof.patterns_tried;
    size_t states = 0;
    if (projection.Search(pattern, &states, out_of_time) != Projection::Result::kUnreachable) return false;
    proof.proved = true;
    proof.pattern = pattern;
    proof.abstract_states = states;
    return true;
  };
  // single goal facts
  for (const auto& h : hoods) {
    if (out_of_time()) break;
    if (attempt(h)) break;
  }
  // pairs whose own facts (outside the shared part) are changed by one operator, then the other pairs
  if (!proof.proved) {
    std::vector<std::pair<size_t, size_t>> coupled, loose;
    for (size_t i = 0; i < hoods.size() && !out_of_time(); ++i) {
      for (size_t j = i + 1; j < hoods.size(); ++j) {
        std::vector<int> only_i, only_j;
        std::set_difference(hoods[i].begin(), hoods[i].end(), hoods[j].begin(), hoods[j].end(),
                            std::back_inserter(only_i));
        std::set_difference(hoods[j].begin(), hoods[j].end(), hoods[i].begin(), hoods[i].end(),
                            std::back_inserter(only_j));
        std::vector<int> ops_i;
        for (int f : only_i) ops_i.insert(ops_i.end(), changers[f].begin(), changers[f].end());
        std::sort(ops_i.begin(), ops_i.end());
        bool shared = false;
        for (int f : only_j)
          for (int o : changers[f]) shared = shared || std::binary_search(ops_i.begin(), ops_i.end(), o);
        (shared ? coupled : loose).push_back({i, j});
      }
    }
    coupled.insert(coupled.end(), loose.begin(), loose.end());
    for (const auto& [i, j] : coupled) {
      if (out_of_time()) break;
      std::vector<int> pattern;
      std::set_union(hoods[i].begin(), hoods[i].end(), hoods[j].begin(), hoods[j].end(), std::back_inserter(pattern));
      if (attempt(pattern)) break;
    }
  }
  proof.seconds = ThreadCpuSeconds() - t0;
  return proof;
}

}  // namespace pushtamp::pddl
