// grounding tests: static facts folded away, reachability pruning, exact conditional effects,
// stratified axioms, quantified goals.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "engine/common/assets.h"
#include "engine/pddl/parser.h"
#include "engine/pddl/state_space.h"
#include "engine/pddl/task.h"
#include "tests/pddl/benchmark_path.h"

namespace pushtamp::pddl {
namespace {

namespace fs = std::filesystem;

Task Ground(const std::string& domain, const std::string& problem) {
  Domain d = ParseDomainFile(Bench(domain, "domain.pddl"));
  Problem p = ParseProblemFile(Bench(domain, problem), d);
  return BuildTask(d, p);
}

int Op(const Task& t, const std::string& name) {
  auto ops = t.FindOperators(name);
  EXPECT_EQ(ops.size(), 1u) << name;
  return ops.empty() ? -1 : ops[0];
}

TEST(PddlGrounding, GripperCountsAndStaticPruning) {
  Domain d = ParseDomainFile(TestTask("gripper-domain.pddl"));
  Task t = BuildTask(d, ParseProblemFile(TestTask("gripper-4balls.pddl"), d));
  // 4 balls, 2 rooms, 2 grippers: move 2x2, pick and drop 4x2x2 each
  EXPECT_EQ(t.operators.size(), 36u);
  // at-robby 2, at 4x2, free 2, carry 4x2
  EXPECT_EQ(t.facts.size(), 20u);
  for (const auto& f : t.facts) {
    EXPECT_NE(f.predicate, "room") << f.name;  // static type predicates are folded in
    EXPECT_NE(f.predicate, "ball") << f.name;
  }
  int pick = Op(t, "(pick ball1 rooma left)");
  ASSERT_GE(pick, 0);
  const Operator& op = t.operators[pick];
  EXPECT_EQ(op.pre_pos.size(), 3u);  // at ball1 rooma, at-robby rooma, free left
  EXPECT_EQ(op.adds.size(), 1u);
  EXPECT_EQ(op.dels.size(), 2u);
  EXPECT_TRUE(t.FindOperators("(pick rooma ball1 left)").empty());  // ill-typed by the static predicates
}

TEST(PddlGrounding, ReachabilityPrunesLogisticsAcrossCities) {
  PUSHTAMP_NEEDS_IPC();
  Task t = Ground("logistics00", "probLOGISTICS-4-0.pddl");
  // trucks only drive within their city: in-city is static
  for (const auto& op : t.operators) {
    if (op.action != "drive-truck") continue;
    ASSERT_EQ(op.args.size(), 4u);
    EXPECT_EQ(op.args[3].substr(0, 3), "cit");
    // the two locations lie in that city
    EXPECT_EQ(op.args[1].substr(op.args[1].size() - 1), op.args[3].substr(3)) << op.name;
    EXPECT_EQ(op.args[2].substr(op.args[2].size() - 1), op.args[3].substr(3)) << op.name;
  }
  EXPECT_GT(t.operators.size(), 0u);
  EXPECT_EQ(t.FindFact("(in-city pos1 cit1)"), -1);
}

TEST(PddlGrounding, MiconicConditionalEffectsAreExact) {
  PUSHTAMP_NEEDS_IPC();
  // f1-0: one passenger p0 from f1 to f0, lift at f0
  Task t = Ground("miconic-fulladl", "f1-0.pddl");
  StateSpace space(t);
  PackedState s = space.InitialState(), n(space.words());
  int boarded = t.FindFact("(boarded p0)"), served = t.FindFact("(served p0)");
  ASSERT_GE(boarded, 0);
  ASSERT_GE(served, 0);
  auto apply = [&](const std::string& name) {
    int chosen = -1;
    for (int o : t.FindOperators(name))
      if (space.IsApplicable(s.data(), o)) chosen = o;
    ASSERT_GE(chosen, 0) << name << " not applicable";
    space.Apply(s.data(), chosen, n.data());
    std::swap(s, n);
  };
  // stopping at f0 first boards nobody and serves nobody
  apply("(stop f0)");
  EXPECT_FALSE(StateSpace::Holds(s.data(), boarded));
  EXPECT_FALSE(StateSpace::Holds(s.data(), served));
  apply("(up f0 f1)");
  apply("(stop f1)");
  EXPECT_TRUE(StateSpace::Holds(s.data(), boarded));
  EXPECT_FALSE(StateSpace::Holds(s.data(), served));  // conditions are read before the stop
  apply("(down f1 f0)");
  apply("(stop f0)");
  EXPECT_FALSE(StateSpace::Holds(s.data(), boarded));
  EXPECT_TRUE(StateSpace::Holds(s.data(), served));
  EXPECT_TRUE(space.IsGoal(s.data()));  // the forall goal, compiled to an axiom
}

TEST(PddlGrounding, PsrAxiomsGiveDerivedFactsInTheInitialState) {
  PUSHTAMP_NEEDS_IPC();
  Task t = Ground("psr-middle", "p01-s17-n2-l2-f30.pddl");
  EXPECT_GT(t.axioms.size(), 100u);
  StateSpace space(t);
  PackedState s = space.InitialState();
  // breaker cb2 is closed onto the faulty line l3: it is affected, so only wait applies
  int affected = t.FindFact("(affected cb2)");
  ASSERT_GE(affected, 0);
  EXPECT_TRUE(t.facts[affected].derived);
  EXPECT_TRUE(StateSpace::Holds(s.data(), affected));
  EXPECT_FALSE(StateSpace::Holds(s.data(), t.FindFact("(affected cb1)")));
  std::vector<int> ops;
  space.ApplicableOperators(s.data(), ops);
  ASSERT_EQ(ops.size(), 1u);
  for (int o : ops) EXPECT_EQ(t.operators[o].action, "wait") << t.operators[o].name;
}

TEST(PddlGrounding, ProblemBuiltInMemoryGrounds) {
  Domain d = ParseDomainFile(TestTask("gripper-domain.pddl"));
  Problem p;
  p.name = "one-ball";
  p.domain_name = d.name;
  for (const char* o : {"ra", "rb", "b", "g"}) p.AddObject(o);
  p.AddInit("room", {"ra"});
  p.AddInit("room", {"rb"});
  p.AddInit("ball", {"b"});
  p.AddInit("gripper", {"g"});
  p.AddInit("at-robby", {"ra"});
  p.AddInit("at", {"b", "ra"});
  p.AddInit("free", {"g"});
  p.goal = Condition::MakeAtom("at", {"b", "rb"});
  Task t = BuildTask(d, p);
  EXPECT_EQ(t.operators.size(), 4u + 2u + 2u);
  ASSERT_EQ(t.goal_pos.size(), 1u);
  EXPECT_EQ(t.facts[t.goal_pos[0]].name, "(at b rb)");
  // an unknown object is reported by name
  p.AddInit("at", {"ghost", "ra"});
  EXPECT_THROW(BuildTask(d, p), Error);
}

TEST(PddlGrounding, UnreachableGoalIsDetected) {
  Domain d = ParseDomainFile(TestTask("gripper-domain.pddl"));
  Problem p = ParseProblemFile(TestTask("gripper-4balls.pddl"), d);
  p.goal = Condition::MakeAtom("at", {"rooma", "ball1"});  // ill-typed: never reachable
  Task t = BuildTask(d, p);
  EXPECT_TRUE(t.goal_impossible);
}

}  // namespace
}  // namespace pushtamp::pddl
