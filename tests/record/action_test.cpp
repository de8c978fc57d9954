#include "engine/record/action.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/record/record_support.h"

namespace pushtamp::record {
namespace {

using testing::Cubes;
using testing::Model;

// the message of the Error apply throws, or "" when it does not throw
std::string ApplyError(teleop::Teleop& t, const nlohmann::json& action, ActionContext& context) {
  try {
    Apply(t, action, "demo.bag: action 3", context);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Action, EachTypeDoesWhatTheTeleopDoes) {
  ActionContext context;
  teleop::Teleop a(Model(), Cubes({{0.5, 0.0}}));
  teleop::Teleop b(Model(), Cubes({{0.5, 0.0}}));
  ASSERT_TRUE(Apply(a, JogJointAction(1, 0.1), "x", context).ok);
  ASSERT_TRUE(b.JogJoint(1, 0.1).ok);
  ASSERT_TRUE(Apply(a, JogToolAction(Eigen::Vector3d(0.01, 0, -0.01), 0.1), "x", context).ok);
  ASSERT_TRUE(b.JogTool(Eigen::Vector3d(0.01, 0, -0.01), 0.1).ok);
  ASSERT_TRUE(Apply(a, GripperAction(0.01), "x", context).ok);
  ASSERT_TRUE(b.SetGripper(0.01).ok);
  ASSERT_TRUE(Apply(a, WaitAction(5), "x", context).ok);
  ASSERT_TRUE(b.Wait(5).ok);
  Eigen::VectorXd q(7);
  q << 0.1, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0;
  ASSERT_TRUE(Apply(a, MoveArmAction(q), "x", context).ok);
  ASSERT_TRUE(b.MoveArmTo(q).ok);
  EXPECT_TRUE(teleop::Compare(a.State(), b.State()).Within(0, 0, 0));
  EXPECT_EQ(a.time_s(), b.time_s());
  // nothing between the fingers: refused, not an error
  const teleop::MoveResult g = Apply(a, GraspAction(), "x", context);
  EXPECT_FALSE(g.ok);
  EXPECT_FALSE(Apply(a, ReleaseAction(), "x", context).ok);
}

TEST(Action, MalformedActionsNameTheSourceAndField) {
  ActionContext context;
  teleop::Teleop t(Model(), Cubes({{0.5, 0.0}}));
  auto expect = [&](const nlohmann::json& action, const std::string& field) {
    const std::string e = ApplyError(t, action, context);
    EXPECT_NE(e.find("demo.bag: action 3"), std::string::npos) << e;
    EXPECT_NE(e.find(field), std::string::npos) << action.dump() << " -> " << e;
  };
  expect({{"type", "fly"}}, "unknown action \"fly\"");
  expect({{"joint", 1}}, "type");
  expect({{"type", "jog_joint"}, {"joint", 9}, {"delta_rad", 0.1}}, "joint");
  expect({{"type", "jog_joint"}, {"joint", 1}}, "delta_rad");
  expect({{"type", "jog_tool"}, {"dp_m", {0, 0}}, {"dyaw_rad", 0}}, "dp_m");
  expect({{"type", "move_arm"}, {"q_rad", {0, 0, 0}}}, "q_rad");
  expect({{"type", "gripper"}, {"finger_m", -0.01}}, "finger_m");
  expect({{"type", "wait"}, {"steps", -1}}, "steps");
  expect({{"type", "push"}, {"cells", {1, 2, 3, 4}}}, "push executor");
  expect({{"type", "execute_plan"}, {"plan", {{"solved", false}}}}, "plan.solved");
  expect(nlohmann::json::array(), "json object");
}

TEST(Action, PlanRoundTripsThroughJson) {
  tamp::SolveResult plan;
  plan.status = tamp::Status::SOLVED;
  plan.home = Eigen::VectorXd::Zero(Model().tree.num_positions());
  tamp::PlanStep s;
  s.action = "pick";
  s.block = "block_0";
  s.finger_m = 0.03;
  s.to = {plan.home, plan.home + Eigen::VectorXd::Constant(plan.home.size(), 0.01)};
  s.approach = {s.to.back()};
  s.X_TB = Eigen::Translation3d(0.01, -0.02, 0.005) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  plan.steps.push_back(s);
  const nlohmann::json j = ExecutePlanAction(plan);
  const tamp::SolveResult back = PlanFromJson(j["plan"], "x");
  ASSERT_EQ(back.steps.size(), 1u);
  EXPECT_EQ(back.steps[0].action, "pick");
  EXPECT_EQ(back.steps[0].block, "block_0");
  ASSERT_EQ(back.steps[0].to.size(), 2u);
  EXPECT_EQ(back.steps[0].to[1], s.to[1]);
  EXPECT_TRUE(back.steps[0].back.empty());
  EXPECT_EQ(back.home, plan.home);
  // the grasp comes back too: the execution checks the cube against it at the pick
  EXPECT_TRUE(back.steps[0].X_TB.isApprox(s.X_TB, 1e-12));
  nlohmann::json graspless = j["plan"];
  graspless["steps"][0].erase("grasp_X_TB");
  try {
    PlanFromJson(graspless, "demo.bag");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("plan.steps[0].grasp_X_TB"), std::string::npos) << e.what();
  }
  nlohmann::json bad = j["plan"];
  bad["steps"][0]["to"][1] = {1, 2};
  try {
    PlanFromJson(bad, "demo.bag");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("plan.steps[0].to[1]"), std::string::npos) << e.what();
  }
}

// the fields of every action are read without a world (the cli checks a whole script before it
// runs any line); what the builders write reads back
TEST(Action, ParseActionReadsWhatTheBuildersWrite) {
  const int arm = static_cast<int>(Model().arm.size());
  EXPECT_EQ(ParseAction(JogJointAction(2, 0.1), "s", arm).joint, 2);
  EXPECT_EQ(ParseAction(JogToolAction({0.01, 0.0, -0.02}, 0.1), "s", arm).dp_W, Eigen::Vector3d(0.01, 0.0, -0.02));
  EXPECT_EQ(ParseAction(MoveArmAction(Eigen::VectorXd::Constant(arm, 0.1)), "s", arm).q_arm.size(), arm);
  EXPECT_EQ(ParseAction(GripperAction(0.03), "s", arm).finger_m, 0.03);
  EXPECT_EQ(ParseAction(GraspAction(), "s", arm).type, "grasp");
  EXPECT_EQ(ParseAction(ReleaseAction(), "s", arm).type, "release");
  EXPECT_EQ(ParseAction(WaitAction(12), "s", arm).steps, 12);
  const ParsedAction push = ParseAction(PushAction({1, 2, 3, 4}, true), "s", arm);
  EXPECT_EQ(push.cells, (push::PushAction{1, 2, 3, 4}));
  EXPECT_TRUE(push.home);
  try {
    ParseAction(JogJointAction(arm, 0.1), "script.jsonl:4", arm);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("script.jsonl:4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("joint"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pushtamp::record
