// unsolvability proofs by projection: they find the miconic tasks whose two passengers board together
// and then block each other, grow patterns from abstract plans that fail on the real task until a
// stranded passenger shows (exact conditions), and never claim a solvable task is unsolvable.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "engine/common/assets.h"
#include "engine/pddl/parser.h"
#include "engine/pddl/planner.h"
#include "engine/pddl/projection.h"
#include "tests/pddl/benchmark_path.h"

namespace pushtamp::pddl {
namespace {

namespace fs = std::filesystem;

Task Ground(const fs::path& domain, const fs::path& problem) {
  Domain d = ParseDomainFile(domain);
  return BuildTask(d, ParseProblemFile(problem, d));
}

bool InPattern(const Task& t, const UnsolvabilityProof& p, const std::string& fact) {
  return std::any_of(p.pattern.begin(), p.pattern.end(), [&](int f) { return t.facts[f].name == fact; });
}

TEST(PddlProjection, ProvesBlockingPassengersUnsolvable) {
  PUSHTAMP_NEEDS_IPC();
  // f16-4: p1 (down to a floor below, no access to p7's destination) and p7 (going up only) both wait
  // on the same floor, so one stop boards both and neither can ever get off. f17-1 is the same with
  // p7 (going down only) and p9 (no access to p7's destination)
  struct Case {
    const char* problem;
    const char* a;
    const char* b;
  };
  for (const Case& c : {Case{"f16-4.pddl", "(boarded p1)", "(boarded p7)"},
                        Case{"f17-1.pddl", "(boarded p7)", "(boarded p9)"}}) {
    Task t = Ground(Bench("miconic-fulladl", "domain.pddl"), Bench("miconic-fulladl", c.problem));
    UnsolvabilityProof p = ProveUnsolvableByProjection(t);
    ASSERT_TRUE(p.proved) << c.problem;
    EXPECT_TRUE(InPattern(t, p, c.a)) << c.problem;
    EXPECT_TRUE(InPattern(t, p, c.b)) << c.problem;
    EXPECT_GT(p.abstract_states, 1u);
  }
}

TEST(PddlProjection, GrowsPatternsFromFlawsUntilAStrandedPassengerShows) {
  PUSHTAMP_NEEDS_IPC();
  // q needs an attendant of its own group on board at every stop; a1 may not be at q's floor and leaves
  // early, a2 goes down only (the file says why there is no plan). bounds alone never see it: the unknown
  // attendant b of the other group may always ride along
  const fs::path domain = Bench("miconic-fulladl", "domain.pddl");
  Task t = Ground(domain, AssetPath("pddl/test/miconic-stranded-attendant.pddl"));
  ProjectionOptions bounds_only;
  bounds_only.refine = false;
  EXPECT_FALSE(ProveUnsolvableByProjection(t, bounds_only).proved);
  UnsolvabilityProof p = ProveUnsolvableByProjection(t);
  ASSERT_TRUE(p.proved);
  EXPECT_GT(p.refinements, 0);
  for (const char* fact : {"(boarded q)", "(boarded a1)", "(boarded a2)"}) EXPECT_TRUE(InPattern(t, p, fact)) << fact;
  EXPECT_FALSE(InPattern(t, p, "(boarded b)"));
  // the same passengers with a1 allowed at f6: the abstract plan turns out to be a real plan
  Task free = Ground(domain, AssetPath("pddl/test/miconic-free-attendant.pddl"));
  UnsolvabilityProof q = ProveUnsolvableByProjection(free);
  EXPECT_FALSE(q.proved);
  EXPECT_TRUE(q.found_plan);
  EXPECT_TRUE(SolveFiles(domain, AssetPath("pddl/test/miconic-free-attendant.pddl")).solved());
}

TEST(PddlProjection, ProvesTheStrandedNeverAloneTaskOfTheBenchmarks) {
  PUSHTAMP_NEEDS_IPC();
  // miconic-fulladl f21-4: p15 (never alone, group A) can ride only with p6 or p10, the group's
  // attendants; p10 may not stop at p15's floor and leaves before it, p6 goes down only
  Task t = Ground(Bench("miconic-fulladl", "domain.pddl"), Bench("miconic-fulladl", "f21-4.pddl"));
  ProjectionOptions o;  // budgets far above the ~0.1 cpu s it needs, so that load cannot fail it
  o.time_budget_s = 10;
  o.refine_budget_s = 5;
  UnsolvabilityProof p = ProveUnsolvableByProjection(t, o);
  ASSERT_TRUE(p.proved) << p.patterns_tried << " patterns, " << p.refinements << " refinements, " << p.seconds << " s";
  for (const char* fact : {"(boarded p15)", "(boarded p6)", "(boarded p10)"}) EXPECT_TRUE(InPattern(t, p, fact)) << fact;
}

TEST(PddlProjection, NeverProvesASolvableTaskUnsolvable) {
  PUSHTAMP_NEEDS_IPC();
  // each has a plan (found by the planner and checked by the validators elsewhere)
  const std::vector<std::pair<std::string, std::string>> solvable = {
      {"miconic-fulladl", "f5-0.pddl"},  {"miconic-fulladl", "f10-0.pddl"}, {"miconic-fulladl", "f17-3.pddl"},
      {"miconic-fulladl", "f28-1.pddl"},
      {"psr-middle", "p05-s34-n3-l2-f50.pddl"}, {"depot", "p02.pddl"},      {"blocks", "probBLOCKS-8-0.pddl"},
      {"gripper", "prob04.pddl"},        {"logistics00", "probLOGISTICS-8-0.pddl"}};
  ProjectionOptions o;
  o.time_budget_s = 1;
  for (const auto& [domain, problem] : solvable) {
    Task t = Ground(Bench(domain, "domain.pddl"), Bench(domain, problem));
    EXPECT_FALSE(ProveUnsolvableByProjection(t, o).proved) << domain << "/" << problem;
  }
  Task tamp = Ground(AssetPath("pddl/test/tamp-domain.pddl"), AssetPath("pddl/test/tamp-two.pddl"));
  EXPECT_FALSE(ProveUnsolvableByProjection(tamp, o).proved);
}

TEST(PddlProjection, SearchRunsTheCheckWhenAsked) {
  PUSHTAMP_NEEDS_IPC();
  SearchOptions o = SearchOptionsByName("lazy-ff");
  o.unsolvability_check_after_s = 0;
  PlanResult r = SolveFiles(Bench("miconic-fulladl", "domain.pddl"), Bench("miconic-fulladl", "f16-4.pddl"), o);
  EXPECT_EQ(r.status, SearchStatus::FAILED);
  EXPECT_TRUE(r.search.proved_unsolvable_by_projection);
  // off by default: the same search only runs into its limit
  SearchOptions plain = SearchOptionsByName("lazy-ff");
  plain.max_expansions = 200;
  PlanResult q = SolveFiles(Bench("miconic-fulladl", "domain.pddl"), Bench("miconic-fulladl", "f16-4.pddl"), plain);
  EXPECT_EQ(q.status, SearchStatus::TIMEOUT);
  EXPECT_FALSE(q.search.proved_unsolvable_by_projection);
}

}  // namespace
}  // namespace pushtamp::pddl
