#include "engine/pddl/heuristic.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <set>

namespace pushtamp::pddl {

namespace {
constexpr int kInf = INT_MAX / 4;
// negated derived facts get exact negated rules only while the cross product stays this small
constexpr double kMaxNegatedRules = 64;
}  // namespace

RelaxedHeuristic::RelaxedHeuristic(const Task& task, HeuristicKind kind) : task_(task), kind_(kind) { Build(); }

int RelaxedHeuristic::NegProp(int fact) {
  if (neg_prop_[fact] < 0) {
    neg_prop_[fact] = num_facts_ + static_cast<int>(neg_fact_.size());
    neg_fact_.push_back(fact);
  }
  return neg_prop_[fact];
}

void RelaxedHeuristic::Build() {
  num_facts_ = static_cast<int>(task_.facts.size());
  neg_prop_.assign(num_facts_, -1);
  for (const auto& op : task_.operators) unit_ = unit_ && (op.cost == 1 || op.cost == 0);

  struct ROp {
    std::vector<int> pre, eff;
    int cost, op;
  };
  std::vector<ROp> rops;

  // rules of each derived fact, for negation
  std::vector<std::vector<int>> rules_of(num_facts_);
  for (size_t a = 0; a < task_.axioms.size(); ++a) rules_of[task_.axioms[a].head].push_back(static_cast<int>(a));

  // derived facts on a cycle of positive dependencies (tarjan's scc, iterative)
  std::vector<char> cyclic(num_facts_, 0);
  {
    std::vector<std::vector<int>> succ(num_facts_);
    for (const auto& ax : task_.axioms)
      for (int f : ax.body_pos)
        if (task_.facts[f].derived) {
          succ[ax.head].push_back(f);
          if (f == ax.head) cyclic[f] = 1;
        }
    std::vector<int> index(num_facts_, -1), low(num_facts_, 0), stack;
    std::vector<char> on_stack(num_facts_, 0);
    std::vector<std::pair<int, size_t>> call;
    int counter = 0;
    for (int root = 0; root < num_facts_; ++root) {
      if (index[root] >= 0 || succ[root].empty()) continue;
      call.push_back({root, 0});
      index[root] = low[root] = counter++;
      stack.push_back(root);
      on_stack[root] = 1;
      while (!call.empty()) {
        auto& [v, i] = call.back();
        if (i < succ[v].size()) {
          int w = succ[v][i++];
          if (index[w] < 0) {
            index[w] = low[w] = counter++;
            stack.push_back(w);
            on_stack[w] = 1;
            call.push_back({w, 0});
          } else if (on_stack[w]) {
            low[v] = std::min(low[v], index[w]);
          }
          continue;
        }
        int done = v;
        call.pop_back();
        if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[done]);
        if (low[done] == index[done]) {
          std::vector<int> comp;
          int w;
          do {
            w = stack.back();
            stack.pop_back();
            on_stack[w] = 0;
            comp.push_back(w);
          } while (w != done);
          if (comp.size() > 1)
            for (int c : comp) cyclic[c] = 1;
        }
      }
    }
  }

  // which derived facts are needed false: closure over negated rule bodies
  std::vector<char> need_neg(num_facts_, 0);
  std::vector<int> work;
  auto need = [&](int f) {
    if (!need_neg[f]) {
      need_neg[f] = 1;
      work.push_back(f);
    }
  };
  for (const auto& op : task_.operators) {
    for (int f : op.pre_neg) need(f);
    for (const auto& ce : op.conditional)
      for (int f : ce.cond_neg) need(f);
  }
  for (int f : task_.goal_neg) need(f);
  for (const auto& ax : task_.axioms)
    for (int f : ax.body_neg) need(f);
  // negated rules: not d <- for every rule of d, one of its body literals is false
  struct NegRule {
    int head;
    std::vector<int> pos, neg;  // facts that must hold / must be false
  };
  std::vector<NegRule> neg_rules;
  std::vector<char> approximate(num_facts_, 0);
  for (size_t w = 0; w < work.size(); ++w) {
    int d = work[w];
    if (!task_.facts[d].derived) continue;
    double product = 1;
    bool always = false;
    for (int a : rules_of[d]) {
      const auto& ax = task_.axioms[a];
      size_t n = ax.body_pos.size() + ax.body_neg.size();
      if (n == 0) always = true;
      product *= static_cast<double>(n);
    }
    if (always) continue;  // d is always true: "not d" is never reachable by rules
    // recursive facts and large products: "not d" counts as free. negating a cycle is unsound
    // (least-fixpoint falsity has no well-founded relaxed derivation), hence the scc test
    if (cyclic[d] || product > kMaxNegatedRules) {
      approximate[d] = 1;
      continue;
    }
    std::vector<NegRule> partial{NegRule{d, {}, {}}};
    for (int a : rules_of[d]) {
      const auto& ax = task_.axioms[a];
      std::vector<NegRule> next;
      for (const auto& pr : partial) {
        for (int f : ax.body_pos) {
          NegRule r = pr;
          r.neg.push_back(f);
          next.push_back(std::move(r));
        }
        for (int f : ax.body_neg) {
          NegRule r = pr;
          r.pos.push_back(f);
          next.push_back(std::move(r));
        }
      }
      partial = std::move(next);
    }
    for (auto& r : partial) {
      for (int f : r.neg) need(f);
      neg_rules.push_back(std::move(r));
    }
  }
  // "fact is false" propositions for every needed fact that is not approximated
  for (int f = 0; f < num_facts_; ++f)
    if (need_neg[f] && !approximate[f]) NegProp(f);
  auto neg_of = [&](int f, std::vector<int>& pre) {
    if (neg_prop_[f] >= 0) pre.push_back(neg_prop_[f]);
  };

  for (size_t o = 0; o < task_.operators.size(); ++o) {
    const auto& op = task_.operators[o];
    ROp base;
    base.cost = op.cost;
    base.op = static_cast<int>(o);
    base.pre = op.pre_pos;
    for (int f : op.pre_neg) neg_of(f, base.pre);
    ROp main = base;
    main.eff = op.adds;
    for (int f : op.dels) neg_of(f, main.eff);
    if (!main.eff.empty()) rops.push_back(main);
    for (const auto& ce : op.conditional) {
      ROp r = base;
      r.pre.insert(r.pre.end(), ce.cond_pos.begin(), ce.cond_pos.end());
      for (int f : ce.cond_neg) neg_of(f, r.pre);
      if (ce.add) {
        r.eff.push_back(ce.fact);
      } else {
        neg_of(ce.fact, r.eff);
      }
      if (!r.eff.empty()) rops.push_back(std::move(r));
    }
  }
  for (const auto& ax : task_.axioms) {
    ROp r;
    r.cost = 0;
    r.op = -1;
    r.pre = ax.body_pos;
    for (int f : ax.body_neg) neg_of(f, r.pre);
    r.eff = {ax.head};
    rops.push_back(std::move(r));
  }
  for (const auto& nr : neg_rules) {
    if (neg_prop_[nr.head] < 0) continue;
    ROp r;
    r.cost = 0;
    r.op = -1;
    r.pre = nr.pos;
    for (int f : nr.neg) neg_of(f, r.pre);
    r.eff = {neg_prop_[nr.head]};
    rops.push_back(std::move(r));
  }

  // flatten
  int props = num_facts_ + static_cast<int>(neg_fact_.size());
  std::vector<std::vector<int>> pre_of(props);
  pre_begin_.push_back(0);
  eff_begin_.push_back(0);
  for (size_t r = 0; r < rops.size(); ++r) {
    auto& ro = rops[r];
    std::sort(ro.pre.begin(), ro.pre.end());
    ro.pre.erase(std::unique(ro.pre.begin(), ro.pre.end()), ro.pre.end());
    base_cost_.push_back(ro.cost);
    op_of_.push_back(ro.op);
    num_pre_.push_back(static_cast<int>(ro.pre.size()));
    for (int p : ro.pre) {
      pre_.push_back(p);
      pre_of[p].push_back(static_cast<int>(r));
    }
    pre_begin_.push_back(static_cast<int>(pre_.size()));
    for (int e : ro.eff) eff_.push_back(e);
    eff_begin_.push_back(static_cast<int>(eff_.size()));
  }
  pre_of_begin_.push_back(0);
  for (int p = 0; p < props; ++p) {
    pre_of_.insert(pre_of_.end(), pre_of[p].begin(), pre_of[p].end());
    pre_of_begin_.push_back(static_cast<int>(pre_of_.size()));
  }
  goal_impossible_ = task_.goal_impossible;
  goal_ = task_.goal_pos;
  for (int f : task_.goal_neg) neg_of(f, goal_);
  std::sort(goal_.begin(), goal_.end());
  goal_.erase(std::unique(goal_.begin(), goal_.end()), goal_.end());

  is_goal_.assign(props, 0);
  for (int g : goal_) is_goal_[g] = 1;
  for (size_t r = 0; r < num_pre_.size(); ++r)
    if (num_pre_[r] == 0) no_pre_.push_back(static_cast<int>(r));
  cost_.assign(props, kInf);
  supporter_.assign(props, -1);
  counter_.assign(rops.size(), 0);
  acc_.assign(rops.size(), 0);
  prop_mark_.assign(props, 0);
  rop_mark_.assign(rops.size(), 0);
  op_mark_.assign(task_.operators.size(), 0);
}

void RelaxedHeuristic::Explore(const uint64_t* s) {
  std::fill(cost_.begin(), cost_.end(), kInf);
  std::copy(num_pre_.begin(), num_pre_.end(), counter_.begin());
  std::fill(acc_.begin(), acc_.end(), 0);
  const bool add = kind_ != HeuristicKind::kMax;
  int* cost = cost_.data();
  int* supporter = supporter_.data();
  // a bucket queue for unit costs, a binary heap otherwise
  for (auto& b : buckets_) b.clear();
  heap_.clear();
  auto reach = [&](int p, int c, int sup) __attribute__((always_inline)) {
    if (c >= cost[p]) return;
    cost[p] = c;
    supporter[p] = sup;
    if (unit_) {
      if (static_cast<size_t>(c) >= buckets_.size()) buckets_.resize(c + 1);
      buckets_[c].push_back(p);
    } else {
      heap_.push_back({-c, p});
      std::push_heap(heap_.begin(), heap_.end());
    }
  };
  const int words = (num_facts_ + 63) / 64;
  for (int w = 0; w < words; ++w) {
    uint64_t bits = s[w];
    while (bits) {
      reach(w * 64 + __builtin_ctzll(bits), 0, -1);
      bits &= bits - 1;
    }
  }
  for (size_t k = 0; k < neg_fact_.size(); ++k) {
    int f = neg_fact_[k];
    if (!((s[f >> 6] >> (f & 63)) & 1u)) reach(num_facts_ + static_cast<int>(k), 0, -1);
  }
  for (int r : no_pre_)
    for (int i = eff_begin_[r]; i < eff_begin_[r + 1]; ++i) reach(eff_[i], base_cost_[r], r);
  int goals_left = static_cast<int>(goal_.size());
  const char* is_goal = is_goal_.data();
  const int* pre_of_begin = pre_of_begin_.data();
  const int* pre_of = pre_of_.data();
  int* counter = counter_.data();
  int* acc = acc_.data();
  size_t bucket = 0, read = 0;  // fifo within a bucket: first reached, first expanded
  while (true) {
    int c, p;
    if (unit_) {
      while (bucket < buckets_.size() && read >= buckets_[bucket].size()) {
        ++bucket;
        read = 0;
      }
      if (bucket >= buckets_.size()) break;
      p = buckets_[bucket][read++];
      c = static_cast<int>(bucket);
    } else {
      if (heap_.empty()) break;
      std::pop_heap(heap_.begin(), heap_.end());
      c = -heap_.back().first;
      p = heap_.back().second;
      heap_.pop_back();
    }
    if (c > cost[p]) continue;
    if (is_goal[p] && --goals_left == 0) break;
    for (int i = pre_of_begin[p]; i < pre_of_begin[p + 1]; ++i) {
      const int r = pre_of[i];
      acc[r] = add ? acc[r] + c : std::max(acc[r], c);
      if (--counter[r] == 0) {
        int v = base_cost_[r] + acc[r];
        if (v >= kInf) v = kInf - 1;
        for (int e = eff_begin_[r]; e < eff_begin_[r + 1]; ++e) reach(eff_[e], v, r);
      }
    }
  }
}

void RelaxedHeuristic::ExtractPlan() {
  plan_.clear();
  preferred_.clear();
  if (++stamp_ == 0) {
    std::fill(prop_mark_.begin(), prop_mark_.end(), 0);
    std::fill(rop_mark_.begin(), rop_mark_.end(), 0);
    std::fill(op_mark_.begin(), op_mark_.end(), 0);
    stamp_ = 1;
  }
  std::vector<int>& stack = stack_;
  stack.assign(goal_.begin(), goal_.end());
  while (!stack.empty()) {
    int p = stack.back();
    stack.pop_back();
    if (prop_mark_[p] == stamp_) continue;
    prop_mark_[p] = stamp_;
    if (cost_[p] == 0) continue;
    int r = supporter_[p];
    if (r < 0 || rop_mark_[r] == stamp_) continue;
    rop_mark_[r] = stamp_;
    bool all_free = true;
    for (int i = pre_begin_[r]; i < pre_begin_[r + 1]; ++i) {
      all_free = all_free && cost_[pre_[i]] == 0;
      stack.push_back(pre_[i]);
    }
    int o = op_of_[r];
    if (o >= 0 && op_mark_[o] != stamp_) {
      op_mark_[o] = stamp_;
      plan_.push_back(o);
      if (all_free) preferred_.push_back(o);
    }
  }
}

int RelaxedHeuristic::Evaluate(const uint64_t* s) {
  plan_.clear();
  preferred_.clear();
  if (goal_impossible_) return kDeadEnd;
  Explore(s);
  int h = 0;
  for (int g : goal_) {
    if (cost_[g] >= kInf) return kDeadEnd;
    h = kind_ == HeuristicKind::kMax ? std::max(h, cost_[g]) : std::min(kInf, h + cost_[g]);
  }
  ExtractPlan();
  if (kind_ == HeuristicKind::kFF) {
    h = 0;
    for (int o : plan_) h += task_.operators[o].cost;
  }
  return h;
}

}  // namespace pushtamp::pddl
