// type-based exploration: the random (h, g) buckets hand back every entry exactly once, in an order
// fixed by the seed, and the searches using them are deterministic with valid plans.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "engine/pddl/plan.h"
#include "engine/pddl/planner.h"
#include "engine/pddl/search.h"
#include "engine/pddl/type_buckets.h"
#include "tests/pddl/benchmark_path.h"

namespace pushtamp::pddl {
namespace {

namespace fs = std::filesystem;

std::vector<int> Drain(uint64_t seed) {
  internal::TypeBuckets<int> b(seed);
  // 200 entries over 12 (h, g) types, pushed in between pops
  std::vector<int> out;
  for (int i = 0; i < 200; ++i) {
    b.Push(i % 4, i % 3, i);
    if (i % 5 == 4) out.push_back(b.Pop());
  }
  EXPECT_EQ(b.size(), 200u - out.size());
  while (!b.empty()) out.push_back(b.Pop());
  return out;
}

TEST(PddlTypeBuckets, EveryEntryOnceInASeededOrder) {
  std::vector<int> a = Drain(1);
  ASSERT_EQ(a.size(), 200u);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 200; ++i) EXPECT_EQ(sorted[i], i);
  EXPECT_EQ(Drain(1), a);
  EXPECT_NE(Drain(2), a);
}

TEST(PddlTypeBuckets, TypeBasedSearchesAreDeterministic) {
  PUSHTAMP_NEEDS_IPC();
  for (const char* search : {"lazy-ff-type", "lazy-lm-type", "lazy-lm-ff-type"}) {
    SearchOptions o = SearchOptionsByName(search);
    o.time_limit_s = 20;
    Task t;
    PlanResult a = SolveFiles(Bench("depot", "domain.pddl"), Bench("depot", "p04.pddl"), o, &t);
    ASSERT_TRUE(a.solved()) << search;
    EXPECT_TRUE(ValidatePlan(t, a.operators).valid) << search;
    PlanResult b = SolveFiles(Bench("depot", "domain.pddl"), Bench("depot", "p04.pddl"), o);
    ASSERT_TRUE(b.solved()) << search;
    EXPECT_EQ(a.operators, b.operators) << search;
    EXPECT_EQ(a.search.expanded, b.search.expanded) << search;
  }
}

}  // namespace
}  // namespace pushtamp::pddl
