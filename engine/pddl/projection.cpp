#include "engine/pddl/projection.h"

#include <algorithm>
#include <functional>
#include <map>

#include "engine/pddl/search.h"

namespace pushtamp::pddl {

namespace internal {

namespace {

bool Bit(const std::vector<uint64_t>& v, int f) { return (v[f >> 6] >> (f & 63)) & 1u; }
// appends the ids of the bits set in both a and b
void AppendSetBits(const std::vector<uint64_t>& a, const std::vector<uint64_t>& b, std::vector<int>& out) {
  for (size_t w = 0; w < a.size(); ++w)
    for (uint64_t bits = a[w] & b[w]; bits; bits &= bits - 1)
      out.push_back(static_cast<int>(w * 64 + __builtin_ctzll(bits)));
}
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

  // exact: a precondition or goal that the bounds leave undecided is decided by Exists (below), and
  // the search keeps parents so that Path() can return the abstract plan to the goal
  Result Search(const std::vector<int>& pattern, size_t* states, const std::function<bool()>& out_of_time,
                bool exact = false) {
    last_ = SearchPattern(pattern, states, out_of_time, exact);
    return last_;
  }
  Result last_result() const { return last_; }

 private:
  Result SearchPattern(const std::vector<int>& pattern, size_t* states, const std::function<bool()>& out_of_time,
                       bool exact) {
    mask_.assign(words_, 0);
    for (int f : pattern) SetBit(mask_, f);
    exact_ = exact;
    if (exact_) EnsureCones();
    parent_.assign(1, -1);
    via_.assign(1, -1);
    goal_state_ = -1;
    relevant_.clear();
    anchored_.assign(task_.facts.size(), {});
    for (size_t o = 0; o < task_.operators.size(); ++o) {
      const Operator& op = task_.operators[o];
      bool touches = false;
      for (int f : op.adds) touches = touches || Bit(mask_, f);
      for (int f : op.dels) touches = touches || Bit(mask_, f);
      for (const auto& ce : op.conditional) touches = touches || Bit(mask_, ce.fact);
      if (!touches) continue;
      // an operator whose precondition has a basic pattern fact is tried only in states where that holds
      int anchor = -1;
      for (int f : op.pre_pos)
        if (Bit(mask_, f)) anchor = f;
      if (anchor >= 0)
        anchored_[anchor].push_back(static_cast<int>(o));
      else
        relevant_.push_back(static_cast<int>(o));
    }
    exists_cache_.clear();
    seen_ = std::make_unique<StateRegistry>(static_cast<int>(words_));
    StateRegistry& seen = *seen_;
    std::vector<uint64_t> s(words_, 0), t(words_, 0);
    for (int f : task_.initial_facts)
      if (Bit(mask_, f)) SetBit(s, f);
    seen.Insert(s.data(), nullptr);
    std::vector<int> unknown, candidates;
    std::vector<std::vector<uint64_t>> successors;
    for (size_t next = 0; next < seen.size(); ++next) {
      // exact checks make a state cost many bound evaluations: then the clock is read at every state
      if (((next & 255) == 255 || exact_) && out_of_time()) return Result::kTooBig;
      s.assign(seen.Get(static_cast<int>(next)), seen.Get(static_cast<int>(next)) + words_);
      Bounds(s, mask_);
      if (GoalPossible() && (!exact_ || Certain(task_.goal_pos, task_.goal_neg) ||
                             ExistsFrom(s, task_.goal_pos, task_.goal_neg))) {
        goal_state_ = static_cast<int>(next);
        return Result::kGoalReachable;
      }
      candidates.assign(relevant_.begin(), relevant_.end());
      for (int f : pattern)
        if (Bit(s, f)) candidates.insert(candidates.end(), anchored_[f].begin(), anchored_[f].end());
      for (int o : candidates) {
        const Operator& op = task_.operators[o];
        if (!Possible(op.pre_pos, op.pre_neg)) continue;
        const bool check = exact_ && !Certain(op.pre_pos, op.pre_neg);
        successors.clear();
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
          if (seen.Find(t.data()) < 0) successors.push_back(t);
        }
        // an undecided precondition is decided only when it would add a state
        if (successors.empty() || (check && !CachedExists(o, s))) continue;
        for (const auto& u : successors) {
          bool fresh = false;
          seen.Insert(u.data(), &fresh);
          if (!fresh) continue;
          parent_.push_back(static_cast<int>(next));
          via_.push_back(o);
          if (seen.size() > options_.max_abstract_states) return Result::kTooBig;
        }
      }
      if (states) *states = seen.size();
    }
    if (states) *states = seen.size();
    return Result::kUnreachable;
  }

 public:
  // the operators and states of the abstract plan found by the last Search (kGoalReachable): state i+1
  // is reached from state i by operator ops[i]
  void Path(std::vector<int>* ops, std::vector<std::vector<uint64_t>>* states) const {
    ops->clear();
    states->clear();
    for (int id = goal_state_; id >= 0; id = parent_[id]) {
      states->emplace_back(seen_->Get(id), seen_->Get(id) + words_);
      if (parent_[id] >= 0) ops->push_back(via_[id]);
    }
    std::reverse(ops->begin(), ops->end());
    std::reverse(states->begin(), states->end());
  }

  // one flaw of the last abstract plan on the real task, as basic facts outside the pattern whose real
  // values the plan could not have: replayed from the initial state, the first operator whose real
  // precondition fails names the facts that every completion satisfying it (found by Exists, real values
  // first) must set otherwise; an operator whose real effects leave the abstract path names the unknown
  // facts of those effects' conditions; a final state that is no goal names the basic facts of the first
  // false goal literal
  struct Flaw {
    enum class Kind { kRealPlan, kPrecondition, kEffect, kGoal } kind = Kind::kRealPlan;
    std::vector<int> facts;
  };
  Flaw FindFlaw() {
    Flaw flaw;
    std::vector<int>& out = flaw.facts;
    std::vector<int> ops;
    std::vector<std::vector<uint64_t>> states;
    Path(&ops, &states);
    std::vector<uint64_t> c(words_, 0), next(words_, 0);
    for (int f : task_.initial_facts) SetBit(c, f);
    std::vector<uint64_t> free_basic(words_);  // basic facts outside the pattern
    for (size_t w = 0; w < words_; ++w) free_basic[w] = ~mask_[w] & basic_[w];
    auto outside = [&](const std::vector<uint64_t>& bits) { AppendSetBits(bits, free_basic, out); };
    // the facts whose values in completion p differ from the real state c
    auto outside_differences = [&](const Partial& p) {
      std::vector<uint64_t> differs(words_);
      for (size_t w = 0; w < words_; ++w) differs[w] = p.known[w] & (p.values[w] ^ c[w]);
      outside(differs);
    };
    for (size_t i = 0; i < ops.size(); ++i) {
      const Operator& op = task_.operators[ops[i]];
      Bounds(c, basic_);
      if (!Possible(op.pre_pos, op.pre_neg)) {
        Partial p{states[i], mask_};
        int budget = kExistsBudget;
        flaw.kind = Flaw::Kind::kPrecondition;
        if (Exists(op.pre_pos, op.pre_neg, p, c, budget)) outside_differences(p);  // else: cannot happen
        return flaw;
      }
      ApplyExact(op, c, next);
      bool same = true;
      for (size_t w = 0; w < words_; ++w) same = same && (next[w] & mask_[w]) == states[i + 1][w];
      if (!same) {
        // the conditions of the pattern effects that the abstract state left open
        Bounds(states[i], mask_);
        std::vector<uint64_t> cone(words_, 0);
        for (const auto& ce : op.conditional) {
          if (!Bit(mask_, ce.fact) || Certain(ce.cond_pos, ce.cond_neg) || !Possible(ce.cond_pos, ce.cond_neg))
            continue;
          for (int f : ce.cond_pos)
            for (size_t w = 0; w < words_; ++w) cone[w] |= cones_[f][w];
          for (int f : ce.cond_neg)
            for (size_t w = 0; w < words_; ++w) cone[w] |= cones_[f][w];
        }
        flaw.kind = Flaw::Kind::kEffect;
        outside(cone);
        return flaw;
      }
      c.swap(next);
    }
    Bounds(c, basic_);
    if (Possible(task_.goal_pos, task_.goal_neg)) return flaw;  // a real plan
    // a goal flaw: the facts a completion reaching the goal sets otherwise than the real final state
    // (only the first of them: a goal over many objects would pull in all at once)
    flaw.kind = Flaw::Kind::kGoal;
    Partial p{states.back(), mask_};
    int budget = kExistsBudget;
    if (!Exists(task_.goal_pos, task_.goal_neg, p, c, budget)) return flaw;
    outside_differences(p);
    if (out.size() > 1) out.erase(out.begin() + 1, out.end());
    return flaw;
  }

 private:
  // bound evaluations one Exists may spend before it gives up (and answers "possible")
  static constexpr int kExistsBudget = 256;

  // a partial state: values of the facts in known
  struct Partial {
    std::vector<uint64_t> values, known;
  };

  // Exists for operator o's precondition from abstract state s, remembered per operator and the pattern
  // facts its precondition depends on (many abstract states differ only elsewhere)
  bool CachedExists(int o, const std::vector<uint64_t>& s) {
    const Operator& op = task_.operators[o];
    std::vector<uint64_t> key(words_ + 1, 0);
    key[words_] = static_cast<uint64_t>(o);
    auto add = [&](int f) {
      for (size_t w = 0; w < words_; ++w) key[w] |= cones_[f][w] & mask_[w];
    };
    for (int f : op.pre_pos) add(f);
    for (int f : op.pre_neg) add(f);
    for (size_t w = 0; w < words_; ++w) key[w] &= s[w];
    // the key holds the true pattern facts of the cone; the cone itself is fixed per operator
    auto it = exists_cache_.find(key);
    if (it != exists_cache_.end()) return it->second;
    const bool ok = ExistsFrom(s, op.pre_pos, op.pre_neg);
    exists_cache_.emplace(std::move(key), ok);
    return ok;
  }

  // Exists from abstract state s, its bounds restored afterwards
  bool ExistsFrom(const std::vector<uint64_t>& s, const std::vector<int>& pos, const std::vector<int>& neg) {
    const std::vector<uint64_t> lower = lower_, upper = upper_;
    Partial p{s, mask_};
    int budget = kExistsBudget;
    const bool ok = Exists(pos, neg, p, initial_, budget);
    lower_ = lower;
    upper_ = upper;
    return ok;
  }

  // is there a state that agrees with p on its known facts in which the condition (pos, not neg) holds?
  // bounds decide when they can; else the unknown basic facts of the undecided literals' cones are fixed:
  // first all at their hint values, then by failed-literal probing (a value that makes the condition
  // impossible forces the other), then by branching, hint first. an exhausted budget answers true, which
  // keeps the projection sound. on true, p holds the completion found (its known facts)
  bool Exists(const std::vector<int>& pos, const std::vector<int>& neg, Partial& p, const std::vector<uint64_t>& hint,
              int& budget) {
    auto set = [&](Partial& q, int f, bool v) {
      SetBit(q.known, f);
      if (v)
        SetBit(q.values, f);
      else
        ClearBit(q.values, f);
    };
    auto evaluate = [&](const Partial& q) {
      --budget;
      Bounds(q.values, q.known);
    };
    evaluate(p);
    if (!Possible(pos, neg)) return false;
    if (Certain(pos, neg) || budget <= 0) return true;
    std::vector<int> free = FreeFacts(pos, neg, p.known);
    if (free.empty()) return true;  // bounds stay loose on cyclic axioms: undecided, so possible
    {
      Partial q = p;
      for (int f : free) set(q, f, Bit(hint, f));
      evaluate(q);
      if (Certain(pos, neg)) {
        p = std::move(q);
        return true;
      }
    }
    for (bool changed = true; changed;) {
      changed = false;
      for (int f : free) {
        if (Bit(p.known, f)) continue;
        for (bool v : {Bit(hint, f), !Bit(hint, f)}) {
          Partial q = p;
          set(q, f, v);
          evaluate(q);
          if (budget <= 0) return true;
          if (Possible(pos, neg)) continue;
          set(p, f, !v);
          changed = true;
          break;
        }
      }
      if (!changed) break;
      evaluate(p);
      if (!Possible(pos, neg)) return false;
      if (Certain(pos, neg) || budget <= 0) return true;
      free = FreeFacts(pos, neg, p.known);
      if (free.empty()) return true;
    }
    const int f = free.front();
    for (bool v : {Bit(hint, f), !Bit(hint, f)}) {
      Partial q = p;
      set(q, f, v);
      if (Exists(pos, neg, q, hint, budget)) {
        p = std::move(q);
        return true;
      }
      if (budget <= 0) return true;
    }
    return false;
  }

  // unknown basic facts in the cones of the condition's literals that the current bounds leave open
  std::vector<int> FreeFacts(const std::vector<int>& pos, const std::vector<int>& neg,
                             const std::vector<uint64_t>& known) const {
    std::vector<uint64_t> cone(words_, 0);
    auto add = [&](int f) {
      for (size_t w = 0; w < words_; ++w) cone[w] |= cones_[f][w];
    };
    for (int f : pos)
      if (Bit(upper_, f) && !Bit(lower_, f)) add(f);
    for (int f : neg)
      if (Bit(upper_, f) && !Bit(lower_, f)) add(f);
    for (size_t w = 0; w < words_; ++w) cone[w] &= ~known[w];
    std::vector<int> out;
    AppendSetBits(cone, basic_, out);
    return out;
  }

  // the basic facts each fact depends on through the axioms (itself for a basic fact)
  void EnsureCones() {
    if (!cones_.empty()) return;
    cones_.assign(task_.facts.size(), std::vector<uint64_t>(words_, 0));
    for (size_t f = 0; f < task_.facts.size(); ++f)
      if (!task_.facts[f].derived) SetBit(cones_[f], static_cast<int>(f));
    for (bool changed = true; changed;) {
      changed = false;
      for (const Axiom& ax : task_.axioms) {
        auto& head = cones_[ax.head];
        auto merge = [&](int g) {
          for (size_t w = 0; w < words_; ++w) {
            const uint64_t u = head[w] | cones_[g][w];
            changed = changed || u != head[w];
            head[w] = u;
          }
        };
        for (int g : ax.body_pos) merge(g);
        for (int g : ax.body_neg) merge(g);
      }
    }
    initial_.assign(words_, 0);
    for (int f : task_.initial_facts) SetBit(initial_, f);
  }

  // the real successor of a real state c (its bounds exact: Bounds(c, basic_) just ran)
  void ApplyExact(const Operator& op, const std::vector<uint64_t>& c, std::vector<uint64_t>& out) const {
    out = c;
    for (int f : op.dels) ClearBit(out, f);
    for (const auto& ce : op.conditional)
      if (!ce.add && Certain(ce.cond_pos, ce.cond_neg)) ClearBit(out, ce.fact);
    for (int f : op.adds) SetBit(out, f);
    for (const auto& ce : op.conditional)
      if (ce.add && Certain(ce.cond_pos, ce.cond_neg)) SetBit(out, ce.fact);
    for (size_t w = 0; w < words_; ++w) out[w] &= basic_[w];
  }

  // lower_ and upper_ bounds of every fact over all states that agree with `values` on the `known` facts
  void Bounds(const std::vector<uint64_t>& values, const std::vector<uint64_t>& known) {
    lower_.assign(words_, 0);
    upper_.assign(words_, 0);
    for (size_t w = 0; w < words_; ++w) {
      lower_[w] = values[w] & known[w] & basic_[w];
      upper_[w] = (values[w] | ~known[w]) & basic_[w];
    }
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
  std::vector<int> relevant_;                 // operators changing the pattern without an anchor
  std::vector<std::vector<int>> anchored_;    // the others, by a basic pattern fact of their precondition
  std::map<std::vector<uint64_t>, bool> exists_cache_;
  bool exact_ = false;
  std::vector<std::vector<uint64_t>> cones_;  // exact mode: basic facts behind each fact
  std::vector<uint64_t> initial_;             // exact mode: the initial state, Exists' hint
  std::unique_ptr<StateRegistry> seen_;       // the last search's states, parent_ and via_ (operator) each
  std::vector<int> parent_, via_;
  int goal_state_ = -1;
  Result last_ = Result::kTooBig;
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
  auto attempt = [&](const std::vector<int>& pattern, bool exact = false, const std::function<bool()>* clock = nullptr) {
    ++proof.patterns_tried;
    size_t states = 0;
    if (projection.Search(pattern, &states, clock ? *clock : out_of_time, exact) != Projection::Result::kUnreachable)
      return false;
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
  // pairs whose own facts (outside the shared part) are changed by one operator
  std::vector<std::pair<size_t, size_t>> coupled, loose;
  if (!proof.proved) {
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
    for (const auto& [i, j] : coupled) {
      if (out_of_time()) break;
      std::vector<int> pattern;
      std::set_union(hoods[i].begin(), hoods[i].end(), hoods[j].begin(), hoods[j].end(), std::back_inserter(pattern));
      if (attempt(pattern)) break;
    }
  }
  // counterexample-guided patterns, on tasks with axioms (where bounds alone lose the links between the
  // quantified parts of a condition): from each goal fact's neighbourhood, the projection is searched
  // with exact condition checks; while its goal is reachable, the first flaw of its abstract plan on the
  // real task names facts whose neighbourhoods join the pattern. an abstract plan that is a real plan
  // ends the attempt (the task is solvable)
  if (!proof.proved && !task.axioms.empty() && options.refine) {
    const double refine_end_s = ThreadCpuSeconds() + options.refine_budget_s;
    std::function<bool()> refine_out_of_time = [&] { return out_of_time() || ThreadCpuSeconds() > refine_end_s; };
    for (size_t i = 0; i < hoods.size() && !proof.proved && !proof.found_plan && !refine_out_of_time(); ++i) {
      std::vector<int> pattern = hoods[i];
      int goal_flaws = 0;
      while (!refine_out_of_time()) {
        if (attempt(pattern, true, &refine_out_of_time)) break;
        if (projection.last_result() != Projection::Result::kGoalReachable) break;
        const Projection::Flaw flaw = projection.FindFlaw();
        if (flaw.kind == Projection::Flaw::Kind::kRealPlan) {
          proof.found_plan = true;
          break;
        }
        // an abstract plan that works but reaches too few goals would grow into the whole task
        if (flaw.kind == Projection::Flaw::Kind::kGoal && ++goal_flaws > options.max_goal_flaws) break;
        const size_t before = pattern.size();
        for (int f : flaw.facts) {
          const std::vector<int> hood = internal::Neighbourhood(task, changers, f, options.max_pattern_facts);
          std::vector<int> merged;
          std::set_union(pattern.begin(), pattern.end(), hood.begin(), hood.end(), std::back_inserter(merged));
          pattern = std::move(merged);
        }
        if (pattern.size() == before) break;
        ++proof.refinements;
      }
    }
  }
  // the other pairs
  if (!proof.proved && !proof.found_plan) {
    for (const auto& [i, j] : loose) {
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
