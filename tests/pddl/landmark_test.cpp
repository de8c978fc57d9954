// landmark tests: the causal landmarks, orderings and counts of a tiny logistics task worked out by
// hand; every landmark holds somewhere on every plan found on benchmark tasks; the landmark searches
// and enforced hill-climbing solve tasks, exhaust unsolvable ones, and expose their state.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "engine/pddl/hill_climbing.h"
#include "engine/pddl/landmarks.h"
#include "engine/pddl/parser.h"
#include "engine/pddl/plan.h"
#include "engine/pddl/planner.h"
#include "engine/pddl/search.h"
#include "engine/pddl/state_space.h"
#include "tests/pddl/benchmark_path.h"

namespace pushtamp::pddl {
namespace {

namespace fs = std::filesystem;

fs::path Tiny(const std::string& file) { return fs::path(PUSHTAMP_TEST_DATA_DIR) / "tasks" / file; }

Task TinyLogistics() {
  Domain d = ParseDomainFile(Tiny("logistics-tiny-domain.pddl"));
  Problem p = ParseProblemFile(Tiny("logistics-tiny-problem.pddl"), d);
  return BuildTask(d, p);
}

std::vector<std::string> Names(const Task& t, const LandmarkGraph& g, const std::vector<int>& lms) {
  std::vector<std::string> out;
  for (int l : lms) out.push_back(t.facts[g.facts()[l]].name);
  std::sort(out.begin(), out.end());
  return out;
}

TEST(PddlLandmarks, TinyLogisticsLandmarksAndOrderings) {
  Task t = TinyLogistics();
  StateSpace space(t);
  PackedState s0 = space.InitialState();
  LandmarkGraph g(t, space.TrueFacts(s0.data()));
  // every plan: the package and truck start at a, the package gets into the truck, the truck reaches b,
  // the package reaches b. nothing else is needed by every plan
  std::vector<int> all(g.size());
  for (int l = 0; l < g.size(); ++l) all[l] = l;
  EXPECT_EQ(Names(t, g, all),
            (std::vector<std::string>{"(at p a)", "(at p b)", "(at t a)", "(at t b)", "(in p t)"}));
  const int in = g.IndexOf(t.FindFact("(in p t)"));
  const int pb = g.IndexOf(t.FindFact("(at p b)"));
  const int tb = g.IndexOf(t.FindFact("(at t b)"));
  ASSERT_GE(in, 0);
  ASSERT_GE(pb, 0);
  ASSERT_GE(tb, 0);
  EXPECT_TRUE(g.is_goal(pb));
  EXPECT_FALSE(g.is_goal(in));
  // natural: everything before the goal; greedy-necessary: the only achiever, unload at b, needs both
  EXPECT_EQ(Names(t, g, g.natural_predecessors(pb)),
            (std::vector<std::string>{"(at p a)", "(at t a)", "(at t b)", "(in p t)"}));
  EXPECT_EQ(Names(t, g, g.greedy_necessary_successors(in)), (std::vector<std::string>{"(at p b)"}));
  EXPECT_EQ(Names(t, g, g.greedy_necessary_successors(tb)), (std::vector<std::string>{"(at p b)"}));
  // load at b needs the package at b first, so (at p a) is not greedy-necessary for (in p t)
  EXPECT_TRUE(g.greedy_necessary_successors(g.IndexOf(t.FindFact("(at p a)"))).empty());
}

// the count after each step of a plan given as ipc lines, starting with the initial state
std::vector<int> CountsAlong(const Task& t, const std::vector<std::string>& steps) {
  StateSpace space(t);
  PackedState s = space.InitialState();
  LandmarkGraph g(t, space.TrueFacts(s.data()));
  std::vector<uint64_t> acc(g.words()), next_acc(g.words());
  g.AcceptInitial(s.data(), acc.data());
  std::vector<int> counts{g.Count(s.data(), acc.data())};
  PackedState next(space.words());
  for (const std::string& step : steps) {
    std::vector<int> ops = t.FindOperators(step);
    EXPECT_EQ(ops.size(), 1u) << step;
    EXPECT_TRUE(space.IsApplicable(s.data(), ops[0])) << step;
    space.Apply(s.data(), ops[0], next.data());
    g.Accept(acc.data(), next.data(), next_acc.data());
    s = next;
    acc = next_acc;
    counts.push_back(g.Count(s.data(), acc.data()));
  }
  return counts;
}

TEST(PddlLandmarks, TinyLogisticsCountAlongPlans) {
  Task t = TinyLogistics();
  // the plan: one landmark less per step, 0 at the goal
  EXPECT_EQ(CountsAlong(t, {"(load p t a)", "(drive t a b)", "(unload p t b)"}), (std::vector<int>{3, 2, 1, 0}));
  // unloading at a again: (in p t) stays accepted but is needed again (greedy-necessary for the goal)
  EXPECT_EQ(CountsAlong(t, {"(load p t a)", "(unload p t a)"}), (std::vector<int>{3, 2, 3}));
}

TEST(PddlLandmarks, EveryLandmarkHoldsOnEveryPlanFound) {
  PUSHTAMP_NEEDS_IPC();
  struct In {
    const char* domain;
    const char* problem;
  };
  for (const In& in : {In{"depot", "p02.pddl"}, In{"depot", "p04.pddl"}, In{"logistics00", "probLOGISTICS-8-0.pddl"},
                       In{"gripper", "prob03.pddl"}, In{"blocks", "probBLOCKS-6-0.pddl"}}) {
    Task t;
    // plans of two different searches
    for (const char* search : {"lazy-ff", "lazy-lm"}) {
      PlanResult r = SolveFiles(Bench(in.domain, "domain.pddl"), Bench(in.domain, in.problem),
                                SearchOptionsByName(search), &t);
      ASSERT_TRUE(r.solved()) << in.problem;
      StateSpace space(t);
      PackedState s = space.InitialState();
      LandmarkGraph g(t, space.TrueFacts(s.data()));
      EXPECT_GE(g.size(), static_cast<int>(t.goal_pos.size()));
      std::vector<char> seen(g.size(), 0);
      PackedState next(space.words());
      for (size_t i = 0;; ++i) {
        for (int l = 0; l < g.size(); ++l) seen[l] |= StateSpace::Holds(s.data(), g.facts()[l]);
        if (i == r.operators.size()) break;
        space.Apply(s.data(), r.operators[i], next.data());
        s = next;
      }
      for (int l = 0; l < g.size(); ++l)
        EXPECT_TRUE(seen[l]) << in.problem << " " << search << ": " << t.facts[g.facts()[l]].name;
    }
  }
}

TEST(PddlLandmarks, LandmarkSearchesExposeTheGraphAndExhaustUnsolvableTasks) {
  PUSHTAMP_NEEDS_IPC();
  Task t = TinyLogistics();
  auto engine = MakeSearch(t, SearchOptionsByName("lazy-lm"));
  ASSERT_EQ(engine->initialize(), SearchStatus::IN_PROGRESS);
  ASSERT_NE(engine->landmark_graph(), nullptr);
  EXPECT_EQ(engine->landmark_graph()->size(), 5);
  EXPECT_GT(engine->open_list_size(), 0u);
  ASSERT_EQ(engine->search(), SearchStatus::SOLVED);
  EXPECT_EQ(engine->plan().size(), 3u);
  EXPECT_EQ(MakeSearch(t, SearchOptionsByName("lazy-ff"))->landmark_graph(), nullptr);
  // miconic f24-1 is unsolvable (53 reachable states): the lazy landmark searches exhaust it
  for (const char* search : {"lazy-lm", "lazy-lm-ff"}) {
    PlanResult r = SolveFiles(Bench("miconic-fulladl", "domain.pddl"), Bench("miconic-fulladl", "f24-1.pddl"),
                              SearchOptionsByName(search));
    EXPECT_EQ(r.status, SearchStatus::FAILED) << search;
  }
}

TEST(PddlHillClimbing, GivesUpOnlyWithoutFallbackAndClimbs) {
  PUSHTAMP_NEEDS_IPC();
  Domain d = ParseDomainFile(Bench("miconic-fulladl", "domain.pddl"));
  Problem p = ParseProblemFile(Bench("miconic-fulladl", "f24-1.pddl"), d);
  Task t = BuildTask(d, p);
  // without the fallback it gets stuck on the unsolvable task and says so; with it, the complete
  // lazy search behind it exhausts the task
  auto alone = internal::MakeEnforcedHillClimbing(t, SearchOptionsByName("ehc"), false);
  EXPECT_EQ(alone->search(), SearchStatus::FAILED);
  auto full = MakeSearch(t, SearchOptionsByName("ehc"));
  EXPECT_EQ(full->search(), SearchStatus::FAILED);
  EXPECT_FALSE(full->gave_up());
  // its statistics include the fallback's: every reachable state was expanded by one or the other
  EXPECT_GE(full->statistics().expanded, alone->statistics().expanded);
  // on gripper hill-climbing alone finds the plan, and stepping shows its breadth-first queue
  Domain gd = ParseDomainFile(Bench("gripper", "domain.pddl"));
  Problem gp = ParseProblemFile(Bench("gripper", "prob02.pddl"), gd);
  Task gt = BuildTask(gd, gp);
  auto ehc = internal::MakeEnforcedHillClimbing(gt, SearchOptionsByName("ehc"), false);
  ASSERT_EQ(ehc->initialize(), SearchStatus::IN_PROGRESS);
  EXPECT_GT(ehc->open_list_size(), 0u);
  ASSERT_EQ(ehc->search(), SearchStatus::SOLVED);
  EXPECT_FALSE(ehc->gave_up());
  EXPECT_TRUE(ValidatePlan(gt, ehc->plan()).valid);
}

}  // namespace
}  // namespace pushtamp::pddl
