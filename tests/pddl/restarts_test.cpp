// restarting lazy greedy search: it leaves the dead-end region plain lazy-ff stays in (miconic f25-3),
// its plans and stepping views are in the task's own operator ids, and the first run is plain lazy-ff.
#include <gtest/gtest.h>

#include <algorithm>

#include "engine/pddl/parser.h"
#include "engine/pddl/plan.h"
#include "engine/pddl/planner.h"
#include "engine/pddl/search.h"
#include "tests/pddl/benchmark_path.h"

namespace pushtamp::pddl {
namespace {

Task Ground(const std::string& domain, const std::string& problem) {
  Domain d = ParseDomainFile(Bench(domain, "domain.pddl"));
  return BuildTask(d, ParseProblemFile(Bench(domain, problem), d));
}

TEST(PddlRestarts, StartsOverWhereLazyGreedyIsStuck) {
  PUSHTAMP_NEEDS_IPC();
  // f25-3: lazy-ff walks into a region of dead ends and does not come out in 30 s; a few runs in other
  // operator orders reach the goal (about 8200 expansions in all with the default budgets)
  Task t = Ground("miconic-fulladl", "f25-3.pddl");
  SearchOptions plain = SearchOptionsByName("lazy-ff");
  plain.max_expansions = 20000;
  auto stuck = MakeSearch(t, plain);
  EXPECT_EQ(stuck->search(), SearchStatus::TIMEOUT);
  SearchOptions restarting = SearchOptionsByName("lazy-ff-restart");
  restarting.max_expansions = 20000;
  auto engine = MakeSearch(t, restarting);
  ASSERT_EQ(engine->search(), SearchStatus::SOLVED);
  EXPECT_GT(engine->statistics().restarts, 0u);
  EXPECT_LT(engine->statistics().expanded, 20000u);
  // the plan is in the task's operator ids (each run permutes a copy of the operators)
  ValidationResult v = ValidatePlan(t, engine->plan());
  EXPECT_TRUE(v.valid) << v.message;
  EXPECT_EQ(engine->plan_cost(), static_cast<int>(engine->plan().size()));
}

TEST(PddlRestarts, SteppingShowsTheCurrentRunInTaskIds) {
  PUSHTAMP_NEEDS_IPC();
  Task t = Ground("miconic-fulladl", "f25-3.pddl");
  SearchOptions o = SearchOptionsByName("lazy-ff-restart");
  o.restart_after_expansions = 50;  // restart often
  auto engine = MakeSearch(t, o);
  ASSERT_EQ(engine->initialize(), SearchStatus::IN_PROGRESS);
  size_t restarts_seen = 0;
  for (int i = 0; i < 3000 && engine->status() == SearchStatus::IN_PROGRESS; ++i) {
    engine->step();
    restarts_seen = engine->statistics().restarts;
    for (const OpenEntry& e : engine->open_list_contents(20)) {
      ASSERT_GE(e.op, 0);
      ASSERT_LT(e.op, static_cast<int>(t.operators.size()));
    }
    for (int op : engine->current_relaxed_plan()) ASSERT_LT(op, static_cast<int>(t.operators.size()));
    // the preferred operators' preconditions hold in the state shown: the ids are mapped back, not the
    // run's own (a permuted id names some other operator, almost never applicable there)
    const std::vector<int> facts = engine->current_state_facts();
    auto holds = [&](int f) { return std::find(facts.begin(), facts.end(), f) != facts.end(); };
    for (int op : engine->current_preferred()) {
      for (int f : t.operators[op].pre_pos) ASSERT_TRUE(holds(f)) << t.operators[op].name << " needs " << t.facts[f].name;
      for (int f : t.operators[op].pre_neg) ASSERT_FALSE(holds(f)) << t.operators[op].name << " needs not " << t.facts[f].name;
    }
  }
  EXPECT_GT(restarts_seen, 0u);
  EXPECT_FALSE(engine->current_state_facts().empty());
  EXPECT_GT(engine->statistics().expanded, 0u);
}

TEST(PddlRestarts, FirstRunIsPlainLazyGreedy) {
  PUSHTAMP_NEEDS_IPC();
  // a task lazy-ff solves without stagnating: the same plan, the same expansions, no restart
  Task t = Ground("logistics00", "probLOGISTICS-8-0.pddl");
  auto plain = MakeSearch(t, SearchOptionsByName("lazy-ff"));
  auto restarting = MakeSearch(t, SearchOptionsByName("lazy-ff-restart"));
  ASSERT_EQ(plain->search(), SearchStatus::SOLVED);
  ASSERT_EQ(restarting->search(), SearchStatus::SOLVED);
  EXPECT_EQ(restarting->plan(), plain->plan());
  EXPECT_EQ(restarting->statistics().expanded, plain->statistics().expanded);
  EXPECT_EQ(restarting->statistics().restarts, 0u);
}

TEST(PddlRestarts, ExhaustedRunProvesUnsolvable) {
  PUSHTAMP_NEEDS_IPC();
  // miconic f21-3 has 42 reachable states: the first run exhausts them
  Task t = Ground("miconic-fulladl", "f21-3.pddl");
  auto engine = MakeSearch(t, SearchOptionsByName("lazy-ff-restart"));
  EXPECT_EQ(engine->search(), SearchStatus::FAILED);
}

}  // namespace
}  // namespace pushtamp::pddl
