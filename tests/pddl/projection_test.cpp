// unsolvability proofs by projection: they find the miconic tasks whose two passengers board together
// and then block each other, and they never claim a solvable task is unsolvable.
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

TEST(PddlProjection, NeverProvesASolvableTaskUnsolvable) {
  // each has a plan (found by the planner and checked by the validators elsewhere)
  const std::vector<std::pair<std::string, std::string>> solvable = {
      {"miconic-fulladl", "f5-0.pddl"},  {"miconic-fulladl", "f10-0.pddl"}, {"miconic-fulladl", "f17-3.pddl"},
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
