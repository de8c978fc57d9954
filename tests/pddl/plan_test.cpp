// plan output and validation: ipc text, and the validator names the first failing step and fact.
#include <gtest/gtest.h>

#include <filesystem>

#include "engine/common/assets.h"
#include "engine/pddl/parser.h"
#include "engine/pddl/plan.h"
#include "engine/pddl/planner.h"
#include "tests/pddl/benchmark_path.h"

namespace pushtamp::pddl {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> PlanFile(const std::string& name) {
  return ParsePlanText(ReadTextFile(fs::path(PUSHTAMP_TEST_DATA_DIR) / "plans" / name));
}

class PddlPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    Domain d = ParseDomainFile(TestTask("gripper-domain.pddl"));
    Problem p = ParseProblemFile(TestTask("gripper-4balls.pddl"), d);
    task_ = BuildTask(d, p);
  }
  Task task_;
};

TEST_F(PddlPlan, ParsesIpcTextLeniently) {
  auto steps = PlanFile("gripper-prob01-valid.plan");
  ASSERT_EQ(steps.size(), 11u);
  EXPECT_EQ(steps[0], "(pick ball1 rooma left)");
  EXPECT_EQ(steps[9], "(drop ball3 roomb left)");
}

TEST_F(PddlPlan, ValidPlanValidates) {
  ValidationResult v = ValidatePlan(task_, PlanFile("gripper-prob01-valid.plan"));
  EXPECT_TRUE(v.valid) << v.message;
  EXPECT_EQ(v.failed_step, -1);
  EXPECT_EQ(v.cost, 11);
}

TEST_F(PddlPlan, NamesTheFirstFailingStepAndPrecondition) {
  ValidationResult v = ValidatePlan(task_, PlanFile("gripper-prob01-wrong-step.plan"));
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 2);
  EXPECT_EQ(v.message, "step 3 (pick ball2 rooma right): not applicable: precondition (at-robby rooma) is false");
}

TEST_F(PddlPlan, NamesAnUnknownAction) {
  ValidationResult v = ValidatePlan(task_, PlanFile("gripper-prob01-unknown-action.plan"));
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 1);
  EXPECT_NE(v.message.find("step 2 (teleport ball1 roomb): no such operator"), std::string::npos) << v.message;
}

TEST_F(PddlPlan, NamesTheUnmetGoal) {
  ValidationResult v = ValidatePlan(task_, PlanFile("gripper-prob01-short.plan"));
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 3);
  // ball1 is delivered; the message names one of the three balls still missing
  EXPECT_EQ(v.message.rfind("after the last step the goal (at ball", 0), 0u) << v.message;
  EXPECT_EQ(v.message.find("ball1"), std::string::npos) << v.message;
  EXPECT_NE(v.message.find(" roomb) is false"), std::string::npos) << v.message;
}

TEST_F(PddlPlan, FormatsIpcPlans) {
  std::vector<int> plan;
  for (const auto& s : PlanFile("gripper-prob01-short.plan")) plan.push_back(task_.FindOperators(s).at(0));
  EXPECT_EQ(FormatPlan(task_, plan),
            "(pick ball1 rooma left)\n(move rooma roomb)\n(drop ball1 roomb left)\n; cost = 3 (unit cost)\n");
}

TEST(PddlPlanCosts, ActionCostsCountInPlanAndValidation) {
  fs::path dir = fs::path(PUSHTAMP_TEST_DATA_DIR) / "malformed";
  Task t;
  PlanResult r = SolveFiles(dir / "base-domain.pddl", dir / "base-problem.pddl", SearchOptionsByName("astar"), &t);
  ASSERT_TRUE(r.solved());
  EXPECT_FALSE(t.unit_cost);
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_EQ(r.steps[0], "(pick h a b)");
  EXPECT_EQ(r.cost, 1);
  EXPECT_EQ(FormatPlan(t, r.operators), "(pick h a b)\n; cost = 1 (general cost)\n");
}

TEST(PddlPlanCosts, AStarFindsTheCheapestNotTheShortestRoute) {
  Task t;
  PlanResult r = SolveFiles(AssetPath("pddl/test/roads-domain.pddl"), AssetPath("pddl/test/roads-problem.pddl"),
                            SearchOptionsByName("astar"), &t);
  ASSERT_TRUE(r.solved());
  EXPECT_EQ(r.steps, (std::vector<std::string>{"(drive a b)", "(drive b c)", "(drive c d)"}));
  EXPECT_EQ(r.cost, 7);
  EXPECT_EQ(t.operators[t.FindOperators("(drive a d)").at(0)].cost, 10);
  ValidationResult v = ValidatePlan(t, r.operators);
  EXPECT_TRUE(v.valid);
  EXPECT_EQ(v.cost, 7);
}

}  // namespace
}  // namespace pushtamp::pddl

namespace pushtamp::pddl {
namespace {

struct LiftedCase {
  fs::path domain, problem;
};

// the lifted replay shares no code with grounding: plans found on the grounded task must hold there
void ExpectGroundedPlansHoldLifted(const std::vector<LiftedCase>& cases) {
  for (const auto& c : cases) {
    Domain d = ParseDomainFile(c.domain);
    Problem p = ParseProblemFile(c.problem, d);
    Task t;
    PlanResult r = Solve(d, p, SearchOptionsByName("lazy-ff"), &t);
    ASSERT_TRUE(r.solved()) << c.problem;
    ValidationResult v = ValidatePlanLifted(d, p, r.steps);
    EXPECT_TRUE(v.valid) << c.problem << ": " << v.message;
    EXPECT_EQ(v.cost, r.cost) << c.problem;
  }
}

TEST(PddlLiftedValidation, PlansFoundOnTheGroundedTaskHoldOnTheLiftedDomain) {
  ExpectGroundedPlansHoldLifted({
      {TestTask("gripper-domain.pddl"), TestTask("gripper-4balls.pddl")},
      {TestTask("logistics-tiny-domain.pddl"), TestTask("logistics-tiny-problem.pddl")},
      {AssetPath("pddl/test/tamp-domain.pddl"), AssetPath("pddl/test/tamp-two.pddl")},
      {AssetPath("pddl/test/roads-domain.pddl"), AssetPath("pddl/test/roads-problem.pddl")},
      {AssetPath("pddl/test/ring-domain.pddl"), AssetPath("pddl/test/ring-problem.pddl")},
  });
}

TEST(PddlLiftedValidation, PlansFoundOnIpcTasksHoldOnTheLiftedDomain) {
  PUSHTAMP_NEEDS_IPC();
  std::vector<LiftedCase> cases = {
      {Bench("gripper", "domain.pddl"), Bench("gripper", "prob02.pddl")},
      {Bench("blocks", "domain.pddl"), Bench("blocks", "probBLOCKS-6-1.pddl")},
      {Bench("logistics00", "domain.pddl"), Bench("logistics00", "probLOGISTICS-5-1.pddl")},
      {Bench("depot", "domain.pddl"), Bench("depot", "p02.pddl")},
      {Bench("psr-middle", "domain.pddl"), Bench("psr-middle", "p01-s17-n2-l2-f30.pddl")},
      {Bench("psr-middle", "domain.pddl"), Bench("psr-middle", "p03-s28-n2-l5-f10.pddl")},
  };
  for (const char* f : {"f3-2.pddl", "f5-3.pddl", "f8-1.pddl", "f12-0.pddl"}) {
    cases.push_back({Bench("miconic-fulladl", "domain.pddl"), Bench("miconic-fulladl", f)});
  }
  ExpectGroundedPlansHoldLifted(cases);
}

TEST(PddlLiftedValidation, RejectsWhatTheGroundedValidatorRejects) {
  Domain d = ParseDomainFile(TestTask("gripper-domain.pddl"));
  Problem p = ParseProblemFile(TestTask("gripper-4balls.pddl"), d);
  ValidationResult wrong = ValidatePlanLifted(d, p, PlanFile("gripper-prob01-wrong-step.plan"));
  EXPECT_FALSE(wrong.valid);
  EXPECT_EQ(wrong.failed_step, 2);
  ValidationResult unknown = ValidatePlanLifted(d, p, PlanFile("gripper-prob01-unknown-action.plan"));
  EXPECT_EQ(unknown.failed_step, 1);
  ValidationResult short_plan = ValidatePlanLifted(d, p, PlanFile("gripper-prob01-short.plan"));
  EXPECT_EQ(short_plan.failed_step, 3);
  EXPECT_FALSE(short_plan.valid);
  EXPECT_TRUE(ValidatePlanLifted(d, p, PlanFile("gripper-prob01-valid.plan")).valid);
}

TEST(PddlLiftedValidation, DerivedUnsafeBlocksThePickInTheLiftedSemanticsToo) {
  Domain d = ParseDomainFile(AssetPath("pddl/test/tamp-domain.pddl"));
  Problem p = ParseProblemFile(AssetPath("pddl/test/tamp-obstructed.pddl"), d);
  EXPECT_FALSE(ValidatePlanLifted(d, p, {"(pick b1 p1)"}).valid);
  EXPECT_TRUE(ValidatePlanLifted(d, p, {"(push b2 p2)", "(pick b1 p1)", "(place-on-plate b1)"}).valid);
}

}  // namespace
}  // namespace pushtamp::pddl
