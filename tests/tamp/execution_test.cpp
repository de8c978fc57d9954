#include "engine/tamp/execution.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <gtest/gtest.h>

#include "tests/tamp/tamp_test_support.h"

#include "engine/common/error.h"
#include "engine/common/rotation.h"
#include "engine/execute/physical_arm.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/authors_scene.h"
#include "engine/sim/world.h"
#include "engine/tamp/solver.h"

namespace pushtamp::tamp {
namespace {

using tamp_tests::Cube;
using tamp_tests::SceneWith;
using tamp_tests::TheSolver;

// the two modes, whatever execute.json's default
execute::ExecuteConfig Kinematic() {
  execute::ExecuteConfig c = execute::DefaultExecuteConfig();
  c.mode = execute::ExecutionMode::kKinematic;
  return c;
}
// 0.5 s of physics with the robot at home, as evaluate settles a scene before its runs
scene::Scene SettledAsEvaluateSettlesIt(scene::Scene s) {
  sim::World w(s, &TheSolver().model().tree);
  w.SetRobotPositions(TheSolver().model().FullPositions(Eigen::Map<const Eigen::VectorXd>(s.robot.q_rad.data(), 7), s.robot.finger_m));
  w.Settle(0.5);
  w.ReadBack(s);
  return s;
}

execute::ExecuteConfig Physical() {
  execute::ExecuteConfig c = execute::DefaultExecuteConfig();
  c.mode = execute::ExecutionMode::kPhysical;
  return c;
}


// --- execution: the checks that make a plan's execution fail ---

// two cubes apart in the bin, solved once: the plan the execution tests break
struct Planned {
  scene::Scene scene;
  SolveResult plan;
};
const Planned& TwoCubes() {
  static const Planned p = [] {
    Planned q;
    q.scene = SceneWith({Cube(0, 0.45, -0.08), Cube(1, 0.55, 0.08)});
    q.plan = TheSolver().solve(q.scene, 20.0);
    return q;
  }();
  return p;
}

bool AnyHas(const std::vector<std::string>& problems, const std::vector<std::string>& words) {
  for (const std::string& p : problems) {
    bool all = true;
    for (const std::string& w : words) all = all && p.find(w) != std::string::npos;
    if (all) return true;
  }
  return false;
}

std::string Joined(const std::vector<std::string>& problems) {
  std::string out;
  for (const std::string& p : problems) out += "\n  " + p;
  return out;
}

// how deep the robot at q is in `body` (> 0: penetration, metres; -1: not touching it)
double DepthIn(const scene::Scene& s, const Eigen::VectorXd& q, const std::string& body) {
  sim::World world(s, &TheSolver().model().tree);
  world.SetRobotPositions(q);
  double depth = -1.0;
  for (const sim::Contact& c : world.RobotContacts(0.05)) {
    if (c.body_a == body || c.body_b == body) depth = std::max(depth, -c.distance_m);
  }
  return depth;
}

// the tool pointing down over the middle of wall_y_min's top, its fingers along the wall (so both
// come down on it, not one either side), its centre z_above_m above the top
Eigen::VectorXd OverWall(const scene::Scene& s, const Eigen::VectorXd& seed, double z_above_m) {
  const robot::RobotModel& model = TheSolver().model();
  const scene::Box* wall = nullptr;
  for (const scene::Box& w : s.walls) {
    if (w.name == "wall_y_min") wall = &w;
  }
  EXPECT_NE(wall, nullptr);
  const robot::InverseKinematics ik(model.tree, model.base_link, model.tool_link);
  const double top_m = wall->p_WB.z() + wall->size_m.z() / 2.0;
  const robot::IkResult r =
      ik.Solve(TopDownPose({wall->p_WB.x(), wall->p_WB.y(), top_m + z_above_m}, M_PI / 2), seed, robot::IkOptions{});
  return r.success ? r.q : Eigen::VectorXd();
}

// as OverWall, lowered in 0.5 mm steps until the robot's deepest point in the wall is as close to
// depth_m as those steps give
Eigen::VectorXd IntoWall(const scene::Scene& s, const Eigen::VectorXd& seed, double depth_m, double* depth_out) {
  Eigen::VectorXd best;
  double best_depth = -1.0;
  for (double z = 0.02; z > -0.03; z -= 0.0005) {
    const Eigen::VectorXd q = OverWall(s, seed, z);
    if (q.size() == 0) continue;
    const double d = DepthIn(s, q, "wall_y_min");
    if (d >= 0 && (best.size() == 0 || std::abs(d - depth_m) < std::abs(best_depth - depth_m))) best = q, best_depth = d;
    if (d > depth_m) break;
  }
  *depth_out = best_depth;
  return best;
}

// the plan with a dip of the first pick's transit into wall_y_min: from home over the wall, down
// to q_dip, up again and home, then on as planned
SolveResult WithDip(const SolveResult& plan, const Eigen::VectorXd& q_over, const Eigen::VectorXd& q_dip) {
  SolveResult r = plan;
  std::vector<Eigen::VectorXd>& to = r.steps[0].to;
  std::vector<Eigen::VectorXd> dipped = {plan.home, q_over, q_dip, q_over};
  dipped.insert(dipped.end(), to.begin(), to.end());
  to = dipped;
  return r;
}

TEST(Execution, TheUnbrokenPlanSucceeds) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  const ExecutionResult e = ExecutePlan(TheSolver().model(), p.scene, p.plan, motion::DefaultMotionConfig(), Kinematic());
  EXPECT_TRUE(e.succeeded()) << Joined(e.problems);
  EXPECT_EQ(e.blocks_on_plate, 2);
}

// a path into a bin wall: a colliding sample, a problem naming the wall, no success. a touch
// shallower than the 2 mm tolerance is no collision (a sign slip in the tolerance would make it one)
TEST(Execution, APathIntoAWallIsACollisionNamingTheWall) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  double shallow_depth = 0, deep_depth = 0;
  // 3 cm over the wall; the dips are seeded from there, so the arm stays on its ik branch
  const Eigen::VectorXd q_over = OverWall(p.scene, p.plan.home, 0.03);
  ASSERT_TRUE(q_over.size());
  const Eigen::VectorXd q_shallow = IntoWall(p.scene, q_over, 0.001, &shallow_depth);
  const Eigen::VectorXd q_deep = IntoWall(p.scene, q_over, 0.01, &deep_depth);
  ASSERT_TRUE(q_shallow.size() && q_deep.size());
  // the configurations are what they claim to be: clear, inside the tolerance, well past it
  ASSERT_EQ(DepthIn(p.scene, q_over, "wall_y_min"), -1.0);
  ASSERT_GT(shallow_depth, 0.0003);
  ASSERT_LT(shallow_depth, 0.0017);
  ASSERT_GT(deep_depth, 0.006);

  const ExecutionResult deep =
      ExecutePlan(TheSolver().model(), p.scene, WithDip(p.plan, q_over, q_deep), motion::DefaultMotionConfig(), Kinematic());
  EXPECT_FALSE(deep.succeeded());
  EXPECT_GT(deep.collisions, 0);
  EXPECT_TRUE(AnyHas(deep.problems, {"pick block_", " to: collision (", "wall_y_min"})) << Joined(deep.problems);

  const ExecutionResult touch =
      ExecutePlan(TheSolver().model(), p.scene, WithDip(p.plan, q_over, q_shallow), motion::DefaultMotionConfig(), Kinematic());
  EXPECT_EQ(touch.collisions, 0) << Joined(touch.problems);
  EXPECT_TRUE(touch.succeeded()) << Joined(touch.problems);
}

// a horizontal unit vector across the fingers' axis (the tool's y) at a pick's grasp: a cube moved
// along it stays clear of the open fingers coming down where it was
Eigen::Vector3d AcrossTheFingers(const SolveResult& plan, const std::string& block) {
  for (const PlanStep& step : plan.steps) {
    if (step.action != "pick" || step.block != block) continue;
    Eigen::Vector3d x_W = (step.X_WB * step.X_TB.inverse()).linear().col(0);
    x_W.z() = 0.0;
    return x_W.normalized();
  }
  ADD_FAILURE() << "no pick of " << block;
  return Eigen::Vector3d::UnitX();
}

// a cube moved 5 cm after the plan was made: the pick finds it away from the planned grasp, does
// not carry it at a distance, and the execution fails naming that cube
TEST(Execution, ACubeMovedAfterPlanningIsNotPickedAndNamed) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  scene::Scene moved = p.scene;
  // towards the bin's centre, across the fingers
  Eigen::Vector3d d = AcrossTheFingers(p.plan, "block_1");
  if (d.head<2>().dot(Eigen::Vector2d(0.5, 0.0) - moved.blocks[1].p_WB.head<2>()) < 0) d = -d;
  moved.blocks[1].p_WB += 0.05 * d;
  const ExecutionResult e = ExecutePlan(TheSolver().model(), moved, p.plan, motion::DefaultMotionConfig(), Kinematic());
  EXPECT_FALSE(e.succeeded());
  EXPECT_TRUE(AnyHas(e.problems, {"pick block_1: the block is 50 mm", "from the planned grasp"})) << Joined(e.problems);
  EXPECT_FALSE(AnyHas(e.problems, {"pick block_0"})) << Joined(e.problems);
  // block_0 went to the plate; block_1 was left where it lay, not carried
  EXPECT_EQ(e.blocks_on_plate, 1);
  const scene::Box* b1 = e.scene_after.FindBlock("block_1");
  ASSERT_NE(b1, nullptr);
  EXPECT_LT((b1->p_WB - moved.blocks[1].p_WB).norm(), 0.005);
}

// a path that starts away from where the previous one ended is a jump no sample checked: a
// problem, and no success, even with every cube on the plate and no colliding sample
TEST(Execution, AJumpBetweenPathsIsAProblemEvenWithEveryCubeOnThePlate) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  ASSERT_EQ(p.plan.steps[1].action, "place");
  SolveResult jump = p.plan;
  Eigen::VectorXd off_home = p.plan.home;
  off_home[0] += 0.05;
  jump.steps[1].to.insert(jump.steps[1].to.begin(), off_home);
  const ExecutionResult e = ExecutePlan(TheSolver().model(), p.scene, jump, motion::DefaultMotionConfig(), Kinematic());
  EXPECT_TRUE(e.all_on_plate());
  EXPECT_EQ(e.collisions, 0);
  ASSERT_EQ(e.problems.size(), 1u) << Joined(e.problems);
  EXPECT_NE(e.problems[0].find("place " + p.plan.steps[1].block + " to: starts away from the robot's configuration"),
            std::string::npos)
      << e.problems[0];
  EXPECT_FALSE(e.succeeded());
}


// --- physical execution (engine/execute): the panda in physics ---

std::vector<Eigen::VectorXd> Reversed(std::vector<Eigen::VectorXd> p) {
  std::reverse(p.begin(), p.end());
  return p;
}

// the first pick of the two-cube plan up to the closed grasp, in physics
struct GraspRun {
  std::unique_ptr<execute::PhysicalArm> arm;
  const PlanStep* step = nullptr;
};
GraspRun GraspFirstPick(const scene::Scene& s, const SolveResult& plan, const execute::ExecuteConfig& config) {
  GraspRun g;
  g.step = &plan.steps[0];
  g.arm = std::make_unique<execute::PhysicalArm>(TheSolver().model(), s, config, plan.home);
  g.arm->set_target(g.step->block);
  g.arm->Release(g.step->finger_m, "open");
  g.arm->Move(g.step->to, "to");
  g.arm->Move(g.step->approach, "approach");
  g.arm->Grasp(g.step->block, "grasp");
  return g;
}

std::string Failures(const execute::PhysicalArm& arm) {
  std::string out;
  for (const execute::FailureEvent& f : arm.failures()) out += std::string(execute::ToString(f.kind)) + ": " + f.what + "; ";
  return out;
}

// the motors follow a planned transit: the arm ends where the path ends, never far behind it
TEST(PhysicalExecution, TheArmsMotorsFollowAPlannedPathClosely) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  execute::PhysicalArm arm(TheSolver().model(), p.scene, Physical(), p.plan.home);
  ASSERT_TRUE(arm.Move(p.plan.steps[0].to, "to")) << Failures(arm);
  const Eigen::VectorXd& q = arm.world().robot_positions();
  for (int i : TheSolver().model().arm) EXPECT_NEAR(q[i], p.plan.steps[0].to.back()[i], 0.01) << "joint " << i;
  EXPECT_GT(arm.max_tracking_error_rad(), 0.0);  // the motors lag a little: the arm is not placed
  EXPECT_LT(arm.max_tracking_error_rad(), Physical().tracking_tolerance_rad);
  // the links are where the kinematics of the measured joints put them
  const auto& tree = TheSolver().model().tree;
  for (const std::string link : {"panda_link4", "panda_hand", "panda_leftfinger", "panda_rightfinger"}) {
    const Eigen::Isometry3d X_fk = tree.LinkPose(q, tree.LinkIndex(link));
    const Eigen::Isometry3d X_sim = arm.world().BodyPose(link);
    EXPECT_LT((X_fk.translation() - X_sim.translation()).norm(), 0.002) << link;
  }
}

// a centred grasp of a free cube: the fingers close until the pads stop on it, the gap is the
// cube's edge, the cube sits between the pads, rises with the hand and arrives on the plate
TEST(PhysicalExecution, ACentredGraspHoldsAFreeCubeBetweenThePadsToThePlate) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  GraspRun g = GraspFirstPick(p.scene, p.plan, Physical());
  ASSERT_FALSE(g.arm->failed()) << Failures(*g.arm);
  EXPECT_NEAR(g.arm->pad_gap_m(), 0.05, 0.001);
  EXPECT_EQ(g.arm->held(), g.step->block);
  const double z0 = g.arm->world().BodyPose(g.step->block).translation().z();
  ASSERT_TRUE(g.arm->Move(Reversed(g.step->approach), "lift")) << Failures(*g.arm);
  const Eigen::Isometry3d X_TB =
      TheSolver().model().ToolPose(g.arm->world().robot_positions()).inverse() * g.arm->world().BodyPose(g.step->block);
  EXPECT_LT(std::abs(X_TB.translation().y()), 0.002);  // between the pads
  EXPECT_GT(g.arm->world().BodyPose(g.step->block).translation().z(), z0 + 0.03);
  // the whole plan: both cubes on the plate, nothing failed, the fingers closed and opened
  const ExecutionResult e = ExecutePlan(TheSolver().model(), p.scene, p.plan, motion::DefaultMotionConfig(), Physical());
  EXPECT_TRUE(e.succeeded()) << Joined(e.problems);
  EXPECT_EQ(e.status(), "success");
  EXPECT_EQ(e.blocks_on_plate, 2);
  EXPECT_GT(e.steps, 1000);  // physics ran at 240 Hz through the motions
  EXPECT_FALSE(e.trace.has_value());  // recorded only when asked for
}

// a hand that lets go must leave the cube where it let it go: opened to the planned width the
// lift leaves the cube behind; "opened" to less than the cube's half width the pads still press on
// it and the lift takes it along, a release failure
TEST(PhysicalExecution, ACubeTheHandDoesNotLetGoIsAFailedRelease) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  for (const bool let_go : {true, false}) {
    SCOPED_TRACE(let_go ? "opened to the planned width" : "opened to 20 mm a finger");
    GraspRun g = GraspFirstPick(p.scene, p.plan, Physical());
    ASSERT_FALSE(g.arm->failed()) << Failures(*g.arm);
    const Eigen::Vector3d p_before = g.arm->world().BodyPose(g.step->block).translation();
    g.arm->Release(let_go ? g.step->finger_m : 0.02, "release");
    g.arm->Move(Reversed(g.step->approach), "retreat");
    const Eigen::Vector3d p_after = g.arm->world().BodyPose(g.step->block).translation();
    if (let_go) {
      EXPECT_FALSE(g.arm->failed()) << Failures(*g.arm);
      EXPECT_LT((p_after - p_before).norm(), 0.002);
    } else {
      ASSERT_TRUE(g.arm->failed());
      EXPECT_EQ(g.arm->failures().front().kind, execute::Failure::kReleaseFailed) << Failures(*g.arm);
      EXPECT_NE(g.arm->failures().front().what.find(g.step->block), std::string::npos);
    }
  }
}

// the cube moved 5 cm along the pads (clear of the open fingers): the fingers close on nothing
TEST(PhysicalExecution, ACubeMovedFiveCentimetresAfterPlanningIsAMissedGrasp) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  scene::Scene moved = p.scene;
  const std::string block = p.plan.steps[0].block;
  scene::Box* b = moved.FindBlock(block);
  ASSERT_NE(b, nullptr);
  Eigen::Vector3d d = AcrossTheFingers(p.plan, block);
  if (d.head<2>().dot(Eigen::Vector2d(0.5, 0.0) - b->p_WB.head<2>()) < 0) d = -d;
  b->p_WB += 0.05 * d;
  const ExecutionResult e = ExecutePlan(TheSolver().model(), moved, p.plan, motion::DefaultMotionConfig(), Physical());
  EXPECT_FALSE(e.succeeded());
  EXPECT_EQ(e.status(), "grasp_missed") << Joined(e.problems);
  EXPECT_TRUE(AnyHas(e.problems, {"grasp_missed: pick " + block + " grasp: the fingers closed to"})) << Joined(e.problems);
}

// the cube gone from where the plan has it: the fingers close on nothing
TEST(PhysicalExecution, ACubeGoneAfterPlanningIsAMissedGrasp) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  scene::Scene moved = p.scene;
  const std::string block = p.plan.steps[0].block;
  scene::Box* b = moved.FindBlock(block);
  ASSERT_NE(b, nullptr);
  b->p_WB = Eigen::Vector3d(0.50, 0.0, b->p_WB.z());  // the bin's centre, far from both picks
  GraspRun g = GraspFirstPick(moved, p.plan, Physical());
  ASSERT_TRUE(g.arm->failed());
  EXPECT_EQ(g.arm->failures().front().kind, execute::Failure::kGraspMissed) << Failures(*g.arm);
  EXPECT_EQ(g.arm->held(), "");
}

// a neighbour 1.5 mm inside the open finger's way down: the finger grazes it
TEST(PhysicalExecution, AFingerGrazingANeighbourByOneAndAHalfMillimetresIsUnplannedContact) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  const PlanStep& pick = p.plan.steps[0];
  scene::Scene s = p.scene;
  const scene::Box* target = s.FindBlock(pick.block);
  ASSERT_NE(target, nullptr);
  // the closing axis: the tool's y at the grasp, level
  Eigen::Vector3d y_W = (pick.X_WB * pick.X_TB.inverse()).linear().col(1);
  y_W.z() = 0.0;
  y_W.normalize();
  // the open finger's outer face: the opening plus the 18 mm finger, from the tool centre
  const double outer_m = pick.finger_m + 0.018;
  scene::Box n = Cube(7, 0, 0);
  n.set_X_WB(Eigen::Isometry3d(Eigen::Translation3d(target->p_WB + (outer_m + 0.025 - 0.0015) * y_W)) *
             Eigen::Isometry3d(target->q_WB));
  s.blocks.push_back(n);
  const ExecutionResult e = ExecutePlan(TheSolver().model(), s, p.plan, motion::DefaultMotionConfig(), Physical());
  EXPECT_FALSE(e.succeeded());
  EXPECT_EQ(e.status(), "unplanned_contact") << Joined(e.problems);
  EXPECT_TRUE(AnyHas(e.problems, {"block_7", "finger"})) << Joined(e.problems);
  // 3.5 mm further out the finger passes it
  s.blocks.back().p_WB += 0.0035 * y_W;
  const ExecutionResult clear = ExecutePlan(TheSolver().model(), s, p.plan, motion::DefaultMotionConfig(), Physical());
  EXPECT_FALSE(AnyHas(clear.problems, {"unplanned_contact", "block_7"})) << Joined(clear.problems);
  EXPECT_EQ(clear.blocks_on_plate, 2) << Joined(clear.problems);
}

// 3 kg between pads of friction 0.1: the 70 N grasp holds 2 * 0.1 * 70 = 14 N, less than its weight
TEST(PhysicalExecution, AHeavyCubeBetweenSlipperyPadsSlipsOrDrops) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  scene::Scene heavy = p.scene;
  for (scene::Box& b : heavy.blocks) b.mass_kg = 3.0;
  execute::ExecuteConfig c = Physical();
  c.pad_friction = 0.1;
  const ExecutionResult e = ExecutePlan(TheSolver().model(), heavy, p.plan, motion::DefaultMotionConfig(), c);
  EXPECT_FALSE(e.succeeded());
  EXPECT_TRUE(e.status() == "slip" || e.status() == "dropped") << e.status() << ": " << Joined(e.problems);
}

// the first case: 20 kg cubes at friction 0.01 never reach the plate
TEST(PhysicalExecution, TwentyKilogramCubesAtFrictionOneHundredthDoNotReachThePlate) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  scene::Scene s = p.scene;
  for (scene::Box& b : s.blocks) {
    b.mass_kg = 20.0;
    b.friction = 0.01;
  }
  const ExecutionResult e = ExecutePlan(TheSolver().model(), s, p.plan, motion::DefaultMotionConfig(), Physical());
  EXPECT_FALSE(e.succeeded());
  EXPECT_EQ(e.blocks_on_plate, 0) << Joined(e.problems);
  EXPECT_NE(e.status(), "success");
}

// a path into the wall is unplanned contact, however shallow (no allowance beyond bullet's margin)
TEST(PhysicalExecution, APathIntoAWallIsUnplannedContactEvenOneMillimetreDeep) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  const Eigen::VectorXd q_over = OverWall(p.scene, p.plan.home, 0.03);
  ASSERT_TRUE(q_over.size());
  double depth = 0;
  const Eigen::VectorXd q_shallow = IntoWall(p.scene, q_over, 0.001, &depth);
  ASSERT_TRUE(q_shallow.size());
  const ExecutionResult e =
      ExecutePlan(TheSolver().model(), p.scene, WithDip(p.plan, q_over, q_shallow), motion::DefaultMotionConfig(), Physical());
  EXPECT_FALSE(e.succeeded());
  EXPECT_EQ(e.status(), "unplanned_contact") << Joined(e.problems);
  EXPECT_TRUE(AnyHas(e.problems, {"wall_y_min"})) << Joined(e.problems);
}

// --- the trace (ExecuteConfig::trace_rate_hz): what the studio replays ---

// the frames of one phase, e.g. "pick block_1 grasp"
std::vector<const execute::TraceFrame*> FramesOf(const execute::ExecutionTrace& t, const std::string& phase) {
  std::vector<const execute::TraceFrame*> out;
  for (const execute::TraceFrame& f : t.frames) {
    if (t.PhaseOf(f) == phase) out.push_back(&f);
  }
  return out;
}

// a traced pick and place: frames at 60 Hz of simulated time from 0 to the end, the fingers
// closing on the cube to its half edge, the cube riding in the hand through the lift and carry,
// the last frame the scene read back
TEST(PhysicalExecution, ATraceShowsTheFingersCloseOnTheCubeAndTheCubeRidingInTheHand) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  execute::ExecuteConfig c = Physical();
  c.trace_rate_hz = 60.0;
  const ExecutionResult e = ExecutePlan(TheSolver().model(), p.scene, p.plan, motion::DefaultMotionConfig(), c);
  ASSERT_TRUE(e.succeeded()) << Joined(e.problems);
  ASSERT_TRUE(e.trace.has_value());
  const execute::ExecutionTrace& t = *e.trace;
  const robot::RobotModel& model = TheSolver().model();
  // the rate: every period from 0, then the end of the run
  ASSERT_GT(t.frames.size(), 60u);
  EXPECT_EQ(t.frames.front().t_s, 0.0);
  EXPECT_NEAR(t.frames.back().t_s, e.simulated_s, 1e-9);
  for (size_t i = 1; i + 1 < t.frames.size(); ++i) {
    ASSERT_NEAR(t.frames[i].t_s - t.frames[i - 1].t_s, 1.0 / 60.0, 1e-6) << "frame " << i;
  }
  EXPECT_GT(t.frames.back().t_s - t.frames[t.frames.size() - 2].t_s, 0.0);
  EXPECT_LE(t.frames.back().t_s - t.frames[t.frames.size() - 2].t_s, 1.0 / 60.0 + 1e-6);
  EXPECT_FALSE(t.failure_t_s.has_value());
  EXPECT_EQ(t.failure_frame, -1);
  // the grasp of the first pick: the fingers close until the pads stop on the cube, at its half edge
  const PlanStep& pick = p.plan.steps[0];
  const int cube = t.BodyIndex(pick.block);
  ASSERT_GE(cube, 0);
  const double half_edge_m = p.scene.FindBlock(pick.block)->size_m.y() / 2.0;
  const auto grasp = FramesOf(t, "pick " + pick.block + " grasp");
  ASSERT_GT(grasp.size(), 5u);
  EXPECT_GT(grasp.front()->q[model.finger], half_edge_m + 0.004);  // open when it began (5 mm beyond)
  for (size_t i = 1; i < grasp.size(); ++i) {
    EXPECT_LE(grasp[i]->q[model.finger], grasp[i - 1]->q[model.finger] + 1e-4) << "grasp frame " << i;
    EXPECT_EQ(grasp[i]->action, 0);
  }
  EXPECT_NEAR(grasp.back()->q[model.finger], half_edge_m, 0.001);
  // the lift and the carries: the cube keeps its place in the hand as the hand moves it away
  std::vector<const execute::TraceFrame*> held = FramesOf(t, "pick " + pick.block + " lift");
  for (const std::string& phase : {"pick " + pick.block + " carry", "place " + pick.block + " carry"}) {
    const auto more = FramesOf(t, phase);
    held.insert(held.end(), more.begin(), more.end());
  }
  ASSERT_GT(held.size(), 30u);
  const Eigen::Isometry3d X_TB0 = model.ToolPose(held.front()->q).inverse() * held.front()->X_WB[cube];
  double moved_m = 0.0, highest_m = 0.0;
  for (const execute::TraceFrame* f : held) {
    const Eigen::Isometry3d X_TB = model.ToolPose(f->q).inverse() * f->X_WB[cube];
    EXPECT_LT((X_TB.translation() - X_TB0.translation()).norm(), 0.005) << "t " << f->t_s;
    moved_m = std::max(moved_m, (f->X_WB[cube].translation() - held.front()->X_WB[cube].translation()).norm());
    highest_m = std::max(highest_m, f->X_WB[cube].translation().z());
  }
  EXPECT_GT(moved_m, 0.1);
  EXPECT_GT(highest_m, half_edge_m + 0.03);
  // the last frame is the scene the execution read back
  for (const scene::Box& b : e.scene_after.blocks) {
    const int k = t.BodyIndex(b.name);
    ASSERT_GE(k, 0) << b.name;
    EXPECT_LT((t.frames.back().X_WB[k].translation() - b.p_WB).norm(), 1e-9) << b.name;
  }
}

// a failed run's trace marks the failure's time and goes on through the settle after it
TEST(PhysicalExecution, AFailedRunsTraceMarksTheFailureAndGoesOnPastIt) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  scene::Scene moved = p.scene;
  const std::string block = p.plan.steps[0].block;
  moved.FindBlock(block)->p_WB = Eigen::Vector3d(0.50, 0.0, moved.FindBlock(block)->p_WB.z());  // gone from the grasp
  execute::ExecuteConfig c = Physical();
  c.trace_rate_hz = 30.0;
  const ExecutionResult e = ExecutePlan(TheSolver().model(), moved, p.plan, motion::DefaultMotionConfig(), c);
  ASSERT_EQ(e.status(), "grasp_missed") << Joined(e.problems);
  ASSERT_TRUE(e.trace.has_value());
  const execute::ExecutionTrace& t = *e.trace;
  ASSERT_TRUE(t.failure_t_s.has_value());
  EXPECT_EQ(*t.failure_t_s, e.failures.front().t_s);
  EXPECT_GT(*t.failure_t_s, 0.5);
  // a frame at the failure's step, in the phase that failed, with the fingers closed on nothing
  ASSERT_GE(t.failure_frame, 0);
  const execute::TraceFrame& at = t.frames[t.failure_frame];
  EXPECT_NEAR(at.t_s, *t.failure_t_s, 1e-9);
  EXPECT_EQ(t.PhaseOf(at), "pick " + block + " grasp");
  EXPECT_EQ(at.action, 0);
  EXPECT_LT(at.q[TheSolver().model().finger], 0.02);
  // it ends after the failure, with the settle, and at the run's end
  EXPECT_GT(t.frames.back().t_s, *t.failure_t_s);
  EXPECT_EQ(t.PhaseOf(t.frames.back()), "settle");
  EXPECT_NEAR(t.frames.back().t_s, e.simulated_s, 1e-9);
  // 30 Hz around the failure's frame
  for (size_t i = 1; i + 1 < t.frames.size(); ++i) {
    if (static_cast<int>(i) == t.failure_frame || static_cast<int>(i) == t.failure_frame + 1) continue;
    ASSERT_NEAR(t.frames[i].t_s - t.frames[i - 1].t_s, 1.0 / 30.0, 1e-6) << "frame " << i;
  }
}

// the kinematic run traces too: the cube attached in the hand, the last frame its scene
TEST(Execution, AKinematicRunIsTracedWhenAsked) {
  const Planned& p = TwoCubes();
  ASSERT_TRUE(p.plan.solved());
  execute::ExecuteConfig c = Kinematic();
  c.trace_rate_hz = 60.0;
  const ExecutionResult e = ExecutePlan(TheSolver().model(), p.scene, p.plan, motion::DefaultMotionConfig(), c);
  ASSERT_TRUE(e.succeeded()) << Joined(e.problems);
  ASSERT_TRUE(e.trace.has_value());
  const execute::ExecutionTrace& t = *e.trace;
  EXPECT_NEAR(t.frames.back().t_s, e.simulated_s, 1e-9);
  const PlanStep& pick = p.plan.steps[0];
  const int cube = t.BodyIndex(pick.block);
  const auto carry = FramesOf(t, "pick " + pick.block + " back");
  ASSERT_FALSE(carry.empty());
  for (const execute::TraceFrame* f : carry) {
    const Eigen::Isometry3d X_TB = TheSolver().model().ToolPose(f->q).inverse() * f->X_WB[cube];
    EXPECT_LT((X_TB.translation() - pick.X_TB.translation()).norm(), 1e-4) << "t " << f->t_s;
  }
  for (const scene::Box& b : e.scene_after.blocks) {
    EXPECT_LT((t.frames.back().X_WB[t.BodyIndex(b.name)].translation() - b.p_WB).norm(), 1e-9) << b.name;
  }
}

// the authors' scene of 4 cubes, seed 40002, settled as evaluate settles it: block_0 lies face to
// face with block_3, pressed against it (bullet gives no contact point between boxes exactly face
// to face, so the grasp saw none). lifting it rubs block_3 with a few newtons, a contact the grasp
// began in, not an unplanned one; a neighbour it dragged would still be disturbed
TEST(PhysicalExecution, LiftingACubeOffANeighbourItTouchesFaceToFaceIsNoUnplannedContact) {
  const scene::Scene s = SettledAsEvaluateSettlesIt(sim::GenerateAuthors(4, 40002, scene::DefaultGeneratorConfig()));
  ASSERT_LT(scene::FootprintGap_m(*s.FindBlock("block_0"), *s.FindBlock("block_3")), 1e-4);
  const SolveResult r = TheSolver().solve(s, 20.0);
  ASSERT_TRUE(r.solved());
  const ExecutionResult e = ExecutePlan(TheSolver().model(), s, r, motion::DefaultMotionConfig(), Physical());
  EXPECT_TRUE(e.succeeded()) << Joined(e.problems);
  EXPECT_EQ(e.blocks_on_plate, 4);
}

// the authors' scene of 4 cubes, seed 40008, settled as evaluate settles it: the cube picked first
// is pressed against a neighbour. lifted straight, the arm's tracking error (about 0.2 mm, docs/tamp.md)
// presses it into the neighbour's face and cube-on-cube friction drags the neighbour beyond the
// neighbour rule; under the lift rule the plan slides the cube 2 mm off first and every cube
// reaches the plate
TEST(PhysicalExecution, APickSlidesTheCubeOffAPressedNeighbourBeforeLiftingIt) {
  const scene::Scene s = SettledAsEvaluateSettlesIt(sim::GenerateAuthors(4, 40008, scene::DefaultGeneratorConfig()));
  const SolveResult r = TheSolver().solve(s, 20.0);
  ASSERT_TRUE(r.solved());
  int peeled = 0;
  for (const PlanStep& step : r.steps) {
    if (step.action != "pick" || step.lift.empty()) continue;
    ++peeled;
    // it starts at the grasp and ends where the carry starts
    EXPECT_LT((step.lift.front() - step.approach.back()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((step.lift.back() - step.approach.front()).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::Vector3d p_grasp = TheSolver().model().ToolPose(step.lift[0]).translation();
    const Eigen::Vector3d p_slid = TheSolver().model().ToolPose(step.lift[1]).translation();
    EXPECT_NEAR((p_slid - p_grasp).head<2>().norm(), 0.002, 1e-4);
    EXPECT_NEAR(p_slid.z(), p_grasp.z(), 1e-4);
  }
  EXPECT_GT(peeled, 0);
  const ExecutionResult e = ExecutePlan(TheSolver().model(), s, r, motion::DefaultMotionConfig(), Physical());
  EXPECT_TRUE(e.succeeded()) << Joined(e.problems);
  EXPECT_EQ(e.blocks_on_plate, 4);

  // the same scene planned without the rule: the straight lift drags the neighbour
  TampConfig off = DefaultTampConfig();
  off.lift_press_gap_m = 0.0;
  const Solver blind(TheSolver().model(), BinPickingFiles::LoadDefault(), off, motion::DefaultMotionConfig());
  const SolveResult straight = blind.solve(s, 20.0);
  ASSERT_TRUE(straight.solved());
  for (const PlanStep& step : straight.steps) EXPECT_TRUE(step.lift.empty());
  const ExecutionResult dragged = ExecutePlan(TheSolver().model(), s, straight, motion::DefaultMotionConfig(), Physical());
  EXPECT_EQ(dragged.status(), "neighbour_disturbed") << Joined(dragged.problems);
}

// the authors' scene of 7 cubes, seed 70047, settled as evaluate settles it. awake in a fresh
// bullet world its resting cubes creep (block_3 slides 0.7 mm and turns 0.01 rad while the arm is
// still on its way): the first pick then fails the neighbour rule on a cube the robot never
// touched. a settled scene starts asleep (execute.json's scene_starts_at_rest) and the plan runs
TEST(PhysicalExecution, ASettledScenesCubesStayWhereTheyAreUntilTheRobotTouchesThem) {
  const scene::Scene s = SettledAsEvaluateSettlesIt(sim::GenerateAuthors(7, 70047, scene::DefaultGeneratorConfig()));
  const SolveResult r = TheSolver().solve(s, 20.0);
  ASSERT_TRUE(r.solved());
  ASSERT_TRUE(Physical().scene_starts_at_rest);
  const ExecutionResult e = ExecutePlan(TheSolver().model(), s, r, motion::DefaultMotionConfig(), Physical());
  EXPECT_TRUE(e.succeeded()) << Joined(e.problems);
  EXPECT_EQ(e.blocks_on_plate, 7);
  execute::ExecuteConfig awake = Physical();
  awake.scene_starts_at_rest = false;
  const ExecutionResult crept = ExecutePlan(TheSolver().model(), s, r, motion::DefaultMotionConfig(), awake);
  EXPECT_EQ(crept.status(), "neighbour_disturbed") << Joined(crept.problems);
}

// the mode is read by name; a wrong one names the choices
TEST(PhysicalExecution, TheModeIsChosenByName) {
  EXPECT_EQ(execute::ExecutionModeByName("physical"), execute::ExecutionMode::kPhysical);
  EXPECT_EQ(execute::ExecutionModeByName("kinematic"), execute::ExecutionMode::kKinematic);
  EXPECT_THROW(execute::ExecutionModeByName("teleport"), Error);
}

}  // namespace
}  // namespace pushtamp::tamp
