#include "engine/pddl/landmarks.h"

#include <algorithm>

namespace pushtamp::pddl {
namespace {

// a relaxed achiever: positive conditions and the facts it adds
struct Achiever {
  std::vector<int> pre;
  std::vector<int> adds;
};

std::vector<Achiever> RelaxedAchievers(const Task& task) {
  std::vector<Achiever> out;
  for (const Operator& op : task.operators) {
    if (!op.adds.empty()) out.push_back({op.pre_pos, op.adds});
    for (const ConditionalEffect& ce : op.conditional) {
      if (!ce.add) continue;
      Achiever a{op.pre_pos, {ce.fact}};
      a.pre.insert(a.pre.end(), ce.cond_pos.begin(), ce.cond_pos.end());
      out.push_back(std::move(a));
    }
  }
  for (const Axiom& ax : task.axioms) out.push_back({ax.body_pos, {ax.head}});
  return out;
}

}  // namespace

LandmarkGraph::LandmarkGraph(const Task& task, const std::vector<int>& initial_true_facts) : task_(task) {
  const int n = static_cast<int>(task.facts.size());
  const int fw = (n + 63) / 64;
  const std::vector<Achiever> achievers = RelaxedAchievers(task);
  // lm sets as bit rows; an empty `reached` row means "not reached yet" (the full set)
  std::vector<uint64_t> lm(static_cast<size_t>(n) * fw, 0);
  std::vector<char> reached(n, 0);
  std::vector<char> initial(n, 0);
  for (int f : initial_true_facts) {
    initial[f] = 1;
    reached[f] = 1;
    lm[static_cast<size_t>(f) * fw + (f >> 6)] |= uint64_t{1} << (f & 63);
  }
  // fixpoint: each pass intersects every reached achiever's union into its adds' sets
  std::vector<uint64_t> u(fw);
  for (bool changed = true; changed;) {
    changed = false;
    for (const Achiever& a : achievers) {
      bool ok = true;
      for (int q : a.pre) ok = ok && reached[q];
      if (!ok) continue;
      std::fill(u.begin(), u.end(), 0);
      for (int q : a.pre)
        for (int w = 0; w < fw; ++w) u[w] |= lm[static_cast<size_t>(q) * fw + w];
      for (int p : a.adds) {
        if (initial[p]) continue;
        uint64_t* row = &lm[static_cast<size_t>(p) * fw];
        const uint64_t self = uint64_t{1} << (p & 63);
        if (!reached[p]) {
          reached[p] = 1;
          for (int w = 0; w < fw; ++w) row[w] = u[w];
          row[p >> 6] |= self;
          changed = true;
          continue;
        }
        for (int w = 0; w < fw; ++w) {
          uint64_t nw = row[w] & (u[w] | (w == (p >> 6) ? self : 0));
          if (nw != row[w]) {
            row[w] = nw;
            changed = true;
          }
        }
      }
    }
  }
  // the landmarks: everything in the goal facts' sets (an unreachable goal gives no landmarks)
  std::vector<uint64_t> all(fw, 0);
  bool goal_reachable = true;
  for (int g : task.goal_pos) goal_reachable = goal_reachable && reached[g];
  if (goal_reachable)
    for (int g : task.goal_pos)
      for (int w = 0; w < fw; ++w) all[w] |= lm[static_cast<size_t>(g) * fw + w];
  index_.assign(n, -1);
  for (int f = 0; f < n; ++f)
    if (Bit(all.data(), f)) {
      index_[f] = static_cast<int>(facts_.size());
      facts_.push_back(f);
    }
  const int k = size();
  words_ = std::max(1, (k + 63) / 64);
  before_.assign(k, {});
  gn_after_.assign(k, {});
  goal_.assign(k, 0);
  for (int g : task.goal_pos)
    if (index_[g] >= 0) goal_[index_[g]] = 1;
  // natural orderings from the sets; greedy-necessary: a precondition every reached achiever shares
  std::vector<std::vector<int>> shared(k);
  std::vector<char> has_achiever(k, 0);
  for (const Achiever& a : achievers) {
    bool ok = true;
    for (int q : a.pre) ok = ok && reached[q];
    if (!ok) continue;
    for (int p : a.adds) {
      const int l = index_[p];
      if (l < 0 || initial[p]) continue;
      std::vector<int> pre;
      for (int q : a.pre)
        if (index_[q] >= 0 && q != p) pre.push_back(index_[q]);
      std::sort(pre.begin(), pre.end());
      pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
      if (!has_achiever[l]) {
        shared[l] = pre;
        has_achiever[l] = 1;
      } else {
        std::vector<int> both;
        std::set_intersection(shared[l].begin(), shared[l].end(), pre.begin(), pre.end(), std::back_inserter(both));
        shared[l] = std::move(both);
      }
    }
  }
  for (int l = 0; l < k; ++l) {
    const int p = facts_[l];
    for (int l2 = 0; l2 < k; ++l2)
      if (l2 != l && Bit(&lm[static_cast<size_t>(p) * fw], facts_[l2])) before_[l].push_back(l2);
    for (int l2 : shared[l]) gn_after_[l2].push_back(l);
  }
}

void LandmarkGraph::AcceptInitial(const uint64_t* state, uint64_t* accepted) const {
  std::fill(accepted, accepted + words_, 0);
  for (int l = 0; l < size(); ++l)
    if (Bit(state, facts_[l]) && before_[l].empty()) accepted[l >> 6] |= uint64_t{1} << (l & 63);
}

void LandmarkGraph::Accept(const uint64_t* parent_accepted, const uint64_t* state, uint64_t* accepted) const {
  std::copy(parent_accepted, parent_accepted + words_, accepted);
  for (int l = 0; l < size(); ++l) {
    if (Bit(parent_accepted, l) || !Bit(state, facts_[l])) continue;
    bool ok = true;
    for (int p : before_[l]) ok = ok && Bit(parent_accepted, p);
    if (ok) accepted[l >> 6] |= uint64_t{1} << (l & 63);
  }
}

int LandmarkGraph::Count(const uint64_t* state, const uint64_t* accepted) const {
  int h = 0;
  for (int l = 0; l < size(); ++l) {
    if (!Bit(accepted, l)) {
      ++h;
      continue;
    }
    if (Bit(state, facts_[l])) continue;
    // accepted but false now: needed again if a goal or greedy-necessary for an unaccepted landmark
    bool needed = goal_[l] != 0;
    for (int s : gn_after_[l]) needed = needed || !Bit(accepted, s);
    if (needed) ++h;
  }
  return h;
}

bool LandmarkGraph::AddsUnaccepted(int op, const uint64_t* accepted) const {
  for (int f : task_.operators[op].adds)
    if (index_[f] >= 0 && !Bit(accepted, index_[f])) return true;
  return false;
}

}  // namespace pushtamp::pddl
