// the tamp-style domain: a derived unsafe-approach (exists + negation) blocks picking an obstructed
// block until the obstruction is pushed aside; graspable is derived from its negation (two strata).
#include <gtest/gtest.h>

#include <algorithm>

#include "engine/common/assets.h"
#include "engine/pddl/parser.h"
#include "engine/pddl/plan.h"
#include "engine/pddl/planner.h"
#include "engine/pddl/state_space.h"

namespace pushtamp::pddl {
namespace {

class PddlTampDomain : public ::testing::Test {
 protected:
  void SetUp() override { domain_ = ParseDomainFile(AssetPath("pddl/test/tamp-domain.pddl")); }
  Task Load(const std::string& problem) {
    Problem p = ParseProblemFile(AssetPath("pddl/test/" + problem), domain_);
    return BuildTask(domain_, p);
  }
  Domain domain_;
};

TEST_F(PddlTampDomain, DerivedUnsafeBlocksThePick) {
  Task t = Load("tamp-obstructed.pddl");
  EXPECT_EQ(t.num_axiom_layers, 2);  // graspable needs unsafe-approach evaluated first
  StateSpace space(t);
  PackedState s = space.InitialState();
  int unsafe = t.FindFact("(unsafe-approach b1 p1)");
  int graspable = t.FindFact("(graspable b1)");
  ASSERT_GE(unsafe, 0);
  ASSERT_GE(graspable, 0);
  EXPECT_TRUE(t.facts[unsafe].derived);
  EXPECT_TRUE(StateSpace::Holds(s.data(), unsafe));
  EXPECT_FALSE(StateSpace::Holds(s.data(), graspable));
  EXPECT_TRUE(StateSpace::Holds(s.data(), t.FindFact("(graspable b3)")));  // nothing obstructs b3
  int pick = t.FindOperators("(pick b1 p1)").at(0);
  EXPECT_FALSE(space.IsApplicable(s.data(), pick));
  // the validator says why
  ValidationResult v = ValidatePlan(t, std::vector<int>{pick});
  EXPECT_EQ(v.failed_step, 0);
  EXPECT_EQ(v.message, "step 1 (pick b1 p1): not applicable: precondition (graspable b1) is false");
  // pushing b2 aside makes the approach safe: the derived atoms follow
  int push = t.FindOperators("(push b2 p2)").at(0);
  PackedState n(space.words());
  space.Apply(s.data(), push, n.data());
  EXPECT_FALSE(StateSpace::Holds(n.data(), unsafe));
  EXPECT_TRUE(StateSpace::Holds(n.data(), graspable));
  EXPECT_TRUE(space.IsApplicable(n.data(), pick));
}

TEST_F(PddlTampDomain, PlannersClearTheApproachBeforePicking) {
  Task t = Load("tamp-obstructed.pddl");
  for (const char* name : {"lazy-ff", "eager-ff", "wastar", "astar"}) {
    auto engine = MakeSearch(t, SearchOptionsByName(name));
    ASSERT_EQ(engine->search(), SearchStatus::SOLVED) << name;
    std::vector<std::string> steps;
    for (int o : engine->plan()) steps.push_back(t.operators[o].name);
    // b2 must be pushed aside or carried away before b1 is picked
    auto pick = std::find(steps.begin(), steps.end(), "(pick b1 p1)");
    ASSERT_NE(pick, steps.end()) << name;
    bool cleared = std::find(steps.begin(), pick, "(push b2 p2)") != pick ||
                   std::find(steps.begin(), pick, "(pick b2 p2)") != pick;
    EXPECT_TRUE(cleared) << name;
    EXPECT_TRUE(ValidatePlan(t, engine->plan()).valid) << name;
    if (std::string(name) == "astar") {
      EXPECT_EQ(steps.size(), 3u);
    }
  }
}

TEST_F(PddlTampDomain, UnobstructedBlockNeedsNoPush) {
  Task t = Load("tamp-free.pddl");
  auto engine = MakeSearch(t, SearchOptionsByName("astar"));
  ASSERT_EQ(engine->search(), SearchStatus::SOLVED);
  ASSERT_EQ(engine->plan().size(), 2u);
  EXPECT_EQ(t.operators[engine->plan()[0]].name, "(pick b1 p1)");
}

TEST_F(PddlTampDomain, ConditionalForallEffectReleasesPushMarks) {
  Task t = Load("tamp-two.pddl");
  auto engine = MakeSearch(t, SearchOptionsByName("astar"));
  ASSERT_EQ(engine->search(), SearchStatus::SOLVED);
  EXPECT_EQ(engine->plan().size(), 5u);  // push b2, pick b1, place b1, pick b3, place b3
  StateSpace space(t);
  PackedState s = space.InitialState(), n(space.words());
  for (const char* step : {"(push b2 p2)", "(pick b1 p1)", "(place-on-plate b1)"}) {
    space.Apply(s.data(), t.FindOperators(step).at(0), n.data());
    std::swap(s, n);
  }
  EXPECT_FALSE(StateSpace::Holds(s.data(), t.FindFact("(pushed-aside b2)")));
  // b2 obstructs p1 again, but b1 has left p1; b3's approach through p1 is now safe
  EXPECT_TRUE(StateSpace::Holds(s.data(), t.FindFact("(graspable b3)")));
}

TEST_F(PddlTampDomain, ProblemsBuiltInMemorySolve) {
  // the stream solver builds problems like this, one per scene
  Problem p;
  p.name = "scene-7";
  p.domain_name = domain_.name;
  for (const char* b : {"target", "blocker1", "blocker2"}) p.AddObject(b, "block");
  for (const char* q : {"q0", "q1", "q2"}) p.AddObject(q, "pose");
  p.AddInit("at", {"target", "q0"});
  p.AddInit("at", {"blocker1", "q1"});
  p.AddInit("at", {"blocker2", "q2"});
  p.AddInit("obstructs", {"q1", "q0"});
  p.AddInit("obstructs", {"q2", "q0"});
  p.AddInit("handempty", {});
  p.goal = Condition::MakeAtom("on-plate", {"target"});
  Task t;
  PlanResult r = Solve(domain_, p, SearchOptionsByName("lazy-ff"), &t);
  ASSERT_TRUE(r.solved());
  EXPECT_TRUE(ValidatePlan(t, r.operators).valid);
  // both blockers are dealt with (pushed aside or carried off) before the target is picked
  auto pick = std::find(r.steps.begin(), r.steps.end(), "(pick target q0)");
  ASSERT_NE(pick, r.steps.end());
  for (const char* b : {"blocker1", "blocker2"}) {
    bool handled = std::any_of(r.steps.begin(), pick, [&](const std::string& s) {
      return s.find(std::string(" ") + b + " ") != std::string::npos;
    });
    EXPECT_TRUE(handled) << b;
  }
}

}  // namespace
}  // namespace pushtamp::pddl
