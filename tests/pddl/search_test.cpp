// search tests: every engine solves a representative benchmark subset with valid plans, a* with
// h_max is optimal, stepping exposes the open list, state and relaxed plan, limits stop the search.
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/pddl/parser.h"
#include "engine/pddl/plan.h"
#include "engine/pddl/planner.h"
#include "engine/pddl/search.h"
#include "tests/pddl/benchmark_path.h"

namespace pushtamp::pddl {
namespace {

namespace fs = std::filesystem;

struct Instance {
  std::string domain, problem;
};

// a fast, representative subset: one mid-size instance per domain (the full sweep is bench_pddl)
const std::vector<Instance> kSubset = {
    {"gripper", "prob04.pddl"},          {"blocks", "probBLOCKS-8-0.pddl"},
    {"logistics00", "probLOGISTICS-8-0.pddl"}, {"depot", "p02.pddl"},
    {"miconic-fulladl", "f5-0.pddl"},    {"psr-middle", "p05-s34-n3-l2-f50.pddl"},
};

class PddlSearchSubset : public ::testing::TestWithParam<std::string> {};

TEST_P(PddlSearchSubset, SolvesWithValidPlans) {
  PUSHTAMP_NEEDS_IPC();
  SearchOptions o = SearchOptionsByName(GetParam());
  o.time_limit_s = 20;
  for (const auto& in : kSubset) {
    if (GetParam() == "astar" && (in.domain == "depot" || in.domain == "logistics00" || in.domain == "blocks")) {
      continue;  // optimal search is for small tasks
    }
    Task t;
    PlanResult r = SolveFiles(Bench(in.domain, "domain.pddl"), Bench(in.domain, in.problem), o, &t);
    ASSERT_TRUE(r.solved()) << in.domain << "/" << in.problem << " " << ToString(r.status);
    ValidationResult v = ValidatePlan(t, r.operators);
    EXPECT_TRUE(v.valid) << in.domain << "/" << in.problem << ": " << v.message;
    EXPECT_EQ(v.cost, r.cost);
    // the printed plan validates as text, too
    ValidationResult vt = ValidatePlan(t, ParsePlanText(FormatPlan(t, r.operators)));
    EXPECT_TRUE(vt.valid) << vt.message;
    EXPECT_GT(r.search.expanded, 0u);
    EXPECT_GE(r.search.evaluated, r.search.expanded);
  }
}

INSTANTIATE_TEST_SUITE_P(Engines, PddlSearchSubset,
                         ::testing::Values("lazy-ff", "lazy-add", "eager-ff", "wastar", "astar", "portfolio", "lazy-lm",
                                           "lazy-lm-ff", "ehc", "lazy-ff-type", "lazy-lm-type", "lazy-lm-ff-type",
                                           "lazy-ff-restart"));

TEST(PddlSearch, AStarWithHmaxIsOptimal) {
  PUSHTAMP_NEEDS_IPC();
  // known optimal lengths: gripper prob01 11 steps, blocks 4-0 6 steps
  SearchOptions o = SearchOptionsByName("astar");
  PlanResult g = SolveFiles(Bench("gripper", "domain.pddl"), Bench("gripper", "prob01.pddl"), o);
  ASSERT_TRUE(g.solved());
  EXPECT_EQ(g.steps.size(), 11u);
  PlanResult b = SolveFiles(Bench("blocks", "domain.pddl"), Bench("blocks", "probBLOCKS-4-0.pddl"), o);
  ASSERT_TRUE(b.solved());
  EXPECT_EQ(b.steps.size(), 6u);
  // greedy search is allowed to be worse, never better
  PlanResult lazy = SolveFiles(Bench("gripper", "domain.pddl"), Bench("gripper", "prob01.pddl"));
  ASSERT_TRUE(lazy.solved());
  EXPECT_GE(lazy.steps.size(), 11u);
}

TEST(PddlSearch, SteppingExposesOpenListStateAndRelaxedPlan) {
  PUSHTAMP_NEEDS_IPC();
  Domain d = ParseDomainFile(Bench("gripper", "domain.pddl"));
  Problem p = ParseProblemFile(Bench("gripper", "prob02.pddl"), d);
  Task t = BuildTask(d, p);
  auto engine = MakeSearch(t, SearchOptionsByName("lazy-ff"));
  EXPECT_EQ(engine->current_state_id(), -1);
  ASSERT_EQ(engine->initialize(), SearchStatus::IN_PROGRESS);
  // the initial state is expanded: its relaxed plan is there and its successors are queued
  EXPECT_EQ(engine->current_state_id(), 0);
  EXPECT_GT(engine->current_h(), 0);
  EXPECT_EQ(static_cast<int>(engine->current_relaxed_plan().size()), engine->current_h());  // unit cost
  EXPECT_FALSE(engine->current_preferred().empty());
  size_t open = engine->open_list_size();
  EXPECT_GT(open, 0u);
  auto entries = engine->open_list_contents(5);
  ASSERT_FALSE(entries.empty());
  EXPECT_LE(entries.size(), 5u);
  EXPECT_EQ(entries[0].state, 0);
  EXPECT_GE(entries[0].op, 0);  // lazy entries carry the operator still to apply
  std::vector<int> facts = engine->current_state_facts();
  EXPECT_FALSE(facts.empty());
  int steps = 0;
  SearchStatus st = SearchStatus::IN_PROGRESS;
  while (st == SearchStatus::IN_PROGRESS && steps < 100000) {
    st = engine->step();
    ++steps;
  }
  ASSERT_EQ(st, SearchStatus::SOLVED);
  EXPECT_GT(steps, 1);
  EXPECT_TRUE(ValidatePlan(t, engine->plan()).valid);
  EXPECT_EQ(engine->step(), SearchStatus::SOLVED);  // finished engines stay finished
}

TEST(PddlSearch, EagerOpenListShowsKeys) {
  PUSHTAMP_NEEDS_IPC();
  Domain d = ParseDomainFile(Bench("blocks", "domain.pddl"));
  Problem p = ParseProblemFile(Bench("blocks", "probBLOCKS-5-0.pddl"), d);
  Task t = BuildTask(d, p);
  auto engine = MakeSearch(t, SearchOptionsByName("astar"));
  engine->initialize();
  engine->step();
  auto entries = engine->open_list_contents(100);
  ASSERT_FALSE(entries.empty());
  for (size_t i = 1; i < entries.size(); ++i) EXPECT_LE(entries[i - 1].key, entries[i].key);
  for (const auto& e : entries) EXPECT_DOUBLE_EQ(e.key, e.g + e.h);
}

TEST(PddlSearch, ExpansionLimitStopsWithTimeout) {
  PUSHTAMP_NEEDS_IPC();
  SearchOptions o = SearchOptionsByName("lazy-ff");
  o.max_expansions = 3;
  PlanResult r = SolveFiles(Bench("depot", "domain.pddl"), Bench("depot", "p03.pddl"), o);
  EXPECT_EQ(r.status, SearchStatus::TIMEOUT);
  EXPECT_EQ(r.search.expanded, 3u);
}

TEST(PddlSearch, UnsolvableTasksFail) {
  PUSHTAMP_NEEDS_IPC();
  // these miconic tasks are unsolvable (conflicting passengers; checked by an independent brute-force
  // search over the lifted semantics): f24-1 has 53 reachable states, f21-3 is a relaxed dead end at once
  for (const char* problem : {"f24-1.pddl", "f21-3.pddl"}) {
    PlanResult r = SolveFiles(Bench("miconic-fulladl", "domain.pddl"), Bench("miconic-fulladl", problem),
                              SearchOptionsByName("lazy-ff"));
    EXPECT_EQ(r.status, SearchStatus::FAILED) << problem;
    EXPECT_GT(r.search.dead_ends, 0u) << problem;
    EXPECT_LE(r.search.expanded, 53u) << problem;
  }
}

TEST(PddlSearch, BreadthFirstIsOptimalAndExhaustsUnsolvableTasks) {
  PUSHTAMP_NEEDS_IPC();
  // unit costs: breadth-first plans are shortest (gripper prob01: 11 steps)
  PlanResult r = SolveFiles(Bench("gripper", "domain.pddl"), Bench("gripper", "prob01.pddl"), SearchOptionsByName("bfs"));
  ASSERT_TRUE(r.solved());
  EXPECT_EQ(r.steps.size(), 11u);
  EXPECT_EQ(r.search.evaluated, 0u);  // blind
  // miconic f10-2 is unsolvable with 63315 reachable states (also counted by an independent script)
  PlanResult u =
      SolveFiles(Bench("miconic-fulladl", "domain.pddl"), Bench("miconic-fulladl", "f10-2.pddl"), SearchOptionsByName("bfs"));
  EXPECT_EQ(u.status, SearchStatus::FAILED);
  EXPECT_EQ(u.search.expanded, 63315u);
}

TEST(PddlSearch, CpuClockLimitStopsWithTimeout) {
  PUSHTAMP_NEEDS_IPC();
  SearchOptions o = SearchOptionsByName("lazy-ff");
  o.time_limit_clock = TimeLimitClock::kThreadCpu;
  o.time_limit_s = 0.05;
  // depot p06 takes far longer than 0.05 s
  PlanResult r = SolveFiles(Bench("depot", "domain.pddl"), Bench("depot", "p06.pddl"), o);
  EXPECT_EQ(r.status, SearchStatus::TIMEOUT);
  EXPECT_GT(r.total_cpu_seconds, 0.0);
}

TEST(PddlSearch, UnknownSearchNameThrows) { EXPECT_THROW(SearchOptionsByName("dfs"), Error); }

}  // namespace
}  // namespace pushtamp::pddl
