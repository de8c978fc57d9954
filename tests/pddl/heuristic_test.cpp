// heuristic soundness on whole state spaces: for small tasks with axioms, negation and conditional
// effects, enumerate every reachable state, compute true goal distances, and check that h_max never
// overestimates, that dead ends reported by any heuristic are real, and that h_FF >= h_max.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <deque>
#include <filesystem>
#include <iostream>

#include "engine/common/assets.h"
#include "engine/pddl/heuristic.h"
#include "engine/pddl/parser.h"
#include "engine/pddl/search.h"
#include "engine/pddl/state_space.h"
#include "tests/pddl/benchmark_path.h"

namespace pushtamp::pddl {
namespace {

namespace fs = std::filesystem;

Task Load(const fs::path& domain, const fs::path& problem) {
  Domain d = ParseDomainFile(domain);
  Problem p = ParseProblemFile(problem, d);
  return BuildTask(d, p);
}

// every reachable state, its successors, and its unit-cost goal distance (INT_MAX: no path)
struct Space {
  std::vector<int> distance;
  size_t goals = 0;
};

Space Explore(const Task& t, StateRegistry& reg, const StateSpace& space, size_t max_states) {
  std::vector<std::vector<int>> preds;
  std::vector<char> is_goal;
  PackedState s0 = space.InitialState(), next(space.words());
  bool fresh = false;
  reg.Insert(s0.data(), &fresh);
  std::vector<int> ops;
  for (size_t id = 0; id < reg.size() && reg.size() <= max_states; ++id) {
    if (preds.size() < reg.size()) preds.resize(reg.size());
    PackedState cur(reg.Get(static_cast<int>(id)), reg.Get(static_cast<int>(id)) + space.words());
    is_goal.push_back(space.IsGoal(cur.data()) ? 1 : 0);
    space.ApplicableOperators(cur.data(), ops);
    for (int o : ops) {
      space.Apply(cur.data(), o, next.data());
      int s = reg.Insert(next.data(), &fresh);
      if (preds.size() <= static_cast<size_t>(s)) preds.resize(s + 1);
      preds[s].push_back(static_cast<int>(id));
    }
  }
  EXPECT_LE(reg.size(), max_states) << "state space too big for this test";
  Space out;
  out.distance.assign(reg.size(), INT_MAX);
  std::deque<int> queue;
  for (size_t s = 0; s < is_goal.size(); ++s)
    if (is_goal[s]) {
      out.distance[s] = 0;
      queue.push_back(static_cast<int>(s));
      ++out.goals;
    }
  while (!queue.empty()) {
    int s = queue.front();
    queue.pop_front();
    for (int p : preds[s])
      if (out.distance[p] == INT_MAX) {
        out.distance[p] = out.distance[s] + 1;
        queue.push_back(p);
      }
  }
  (void)t;
  return out;
}

void CheckSoundness(const Task& t, size_t max_states, bool solvable) {
  StateSpace space(t);
  StateRegistry reg(space.words());
  Space sp = Explore(t, reg, space, max_states);
  RelaxedHeuristic hmax(t, HeuristicKind::kMax), hadd(t, HeuristicKind::kAdd), hff(t, HeuristicKind::kFF);
  size_t dead = 0, real_dead = 0;
  for (size_t s = 0; s < reg.size(); ++s) {
    const uint64_t* bits = reg.Get(static_cast<int>(s));
    int d = sp.distance[s];
    int m = hmax.Evaluate(bits), a = hadd.Evaluate(bits), f = hff.Evaluate(bits);
    real_dead += d == INT_MAX ? 1 : 0;
    if (m == RelaxedHeuristic::kDeadEnd) {
      ++dead;
      ASSERT_EQ(d, INT_MAX) << "state " << s << " reported dead but the goal is " << d << " steps away";
      EXPECT_EQ(a, RelaxedHeuristic::kDeadEnd);
      EXPECT_EQ(f, RelaxedHeuristic::kDeadEnd);
      continue;
    }
    ASSERT_NE(a, RelaxedHeuristic::kDeadEnd);
    ASSERT_NE(f, RelaxedHeuristic::kDeadEnd);
    if (d != INT_MAX) {
      ASSERT_LE(m, d) << "h_max overestimates in state " << s;
    }
    EXPECT_GE(a, m);
    EXPECT_GE(f, m);
    if (d == 0) {
      EXPECT_EQ(f, 0) << "goal state " << s;
    }
  }
  EXPECT_EQ(sp.goals > 0, solvable);
  if (!solvable) {
    EXPECT_GT(dead, 0u);
  }
  std::cout << "  " << reg.size() << " states, " << sp.goals << " goal, " << real_dead << " with no path, " << dead
            << " detected by the heuristic\n";
}

TEST(PddlHeuristic, SoundOnMiconicStateSpaces) {
  PUSHTAMP_NEEDS_IPC();
  // quantified preconditions and goal, conditional effects, derived predicates, negation
  for (const char* p : {"f3-0.pddl", "f3-2.pddl", "f4-1.pddl", "f5-3.pddl"}) {
    SCOPED_TRACE(p);
    CheckSoundness(Load(Bench("miconic-fulladl", "domain.pddl"), Bench("miconic-fulladl", p)), 20000, true);
  }
  // unsolvable (53 reachable states): dead ends must be found, and only there
  CheckSoundness(Load(Bench("miconic-fulladl", "domain.pddl"), Bench("miconic-fulladl", "f24-1.pddl")), 20000, false);
}

TEST(PddlHeuristic, SoundOnPsrStateSpace) {
  PUSHTAMP_NEEDS_IPC();
  // recursive derived predicates and a forall over derived facts in every precondition
  CheckSoundness(Load(Bench("psr-middle", "domain.pddl"), Bench("psr-middle", "p01-s17-n2-l2-f30.pddl")), 20000,
                 true);
}

TEST(PddlHeuristic, SoundOnCyclicDerivedPredicates) {
  // "not powered a" needs "not powered c" needs "not powered b" needs "not powered a": only cutting
  // the source breaks the cycle, which exact negated rules cannot see
  Task t = Load(AssetPath("pddl/test/ring-domain.pddl"), AssetPath("pddl/test/ring-problem.pddl"));
  CheckSoundness(t, 100, true);
  auto engine = MakeSearch(t, SearchOptionsByName("lazy-ff"));
  ASSERT_EQ(engine->search(), SearchStatus::SOLVED);
  ASSERT_EQ(engine->plan().size(), 1u);
  EXPECT_EQ(t.operators[engine->plan()[0]].name, "(cut b)");
}

TEST(PddlHeuristic, SoundOnTampDomain) {
  CheckSoundness(Load(AssetPath("pddl/test/tamp-domain.pddl"), AssetPath("pddl/test/tamp-two.pddl")), 20000, true);
  CheckSoundness(Load(AssetPath("pddl/test/tamp-domain.pddl"), AssetPath("pddl/test/tamp-obstructed.pddl")), 20000,
                 true);
}

}  // namespace
}  // namespace pushtamp::pddl
