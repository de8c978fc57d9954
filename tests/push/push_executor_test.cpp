#include "engine/push/push_executor.h"

#include <optional>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/common/rotation.h"
#include "engine/execute/execute_config.h"
#include "engine/perception/images.h"
#include "engine/motion/robot_collision_checker.h"
#include "engine/render/egl_context.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/scene_json.h"
#include "engine/sim/world.h"

namespace pushtamp::push {
namespace {

// one gl context, observer and executor for the whole suite
class PushTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    context_ = render::EglContext::Create().release();
    model_ = new robot::RobotModel(robot::RobotModel::LoadDefault());
    observer_ = new perception::Observer(perception::DefaultObservationConfig());
  }
  static void TearDownTestSuite() {
    delete observer_;
    delete model_;
    delete context_;
  }

  PushResult Push(const scene::Scene& s, PushAction a, const PushConfig& config = DefaultPushConfig(),
                  std::optional<execute::ExecutionMode> mode = std::nullopt) {
    PushExecutor executor(*model_, *observer_, config, motion::DefaultMotionConfig());
    if (mode) {
      execute::ExecuteConfig e = execute::DefaultExecuteConfig();
      e.push_mode = *mode;
      executor.set_execute_config(e);
    }
    const Eigen::VectorXd q =
        model_->FullPositions(Eigen::Map<const Eigen::VectorXd>(s.robot.q_rad.data(), 7), s.robot.finger_m);
    return executor.Execute(s, a, q);
  }

  static scene::Scene Interlock() { return scene::GenerateInterlock(4, 3, scene::DefaultGeneratorConfig()); }

  static render::EglContext* context_;
  static robot::RobotModel* model_;
  static perception::Observer* observer_;
};
render::EglContext* PushTest::context_ = nullptr;
robot::RobotModel* PushTest::model_ = nullptr;
perception::Observer* PushTest::observer_ = nullptr;

TEST_F(PushTest, PushThroughTheInterlockMovesBlocks) {
  const scene::Scene s = Interlock();
  // from y = -0.13 (clear of the lattice) through the bin centre to y = +0.04
  const PushResult r = Push(s, {10, 2, 10, 19});
  ASSERT_TRUE(r.valid_i) << r.reason_i;
  EXPECT_TRUE(r.valid_e) << r.reason_e;
  EXPECT_TRUE(r.valid_c) << r.reason_c;
  EXPECT_TRUE(r.valid());
  EXPECT_GT(r.objects_l2, r.epsilon);
  EXPECT_FALSE(r.scene_reset);
  // the blocks really moved in the scene handed back, and the scene is still a valid one
  double moved = 0.0;
  for (size_t i = 0; i < s.blocks.size(); ++i) moved = std::max(moved, (r.scene_after.blocks[i].p_WB - s.blocks[i].p_WB).norm());
  EXPECT_GT(moved, 0.02);
  EXPECT_NO_THROW(scene::Validate(r.scene_after, "after"));
  EXPECT_GT(r.trajectory.q.size(), 10u);
  // the observation handed on for the next push is the scene after, as observed afresh
  const perception::Observation fresh = observer_->Observe(r.scene_after);
  EXPECT_EQ(perception::ImageDifferenceL2(r.observation_after.objects, fresh.objects), 0.0);
  EXPECT_EQ(perception::ImageDifferenceL2(r.observation_after.bin, fresh.bin), 0.0);
}

TEST_F(PushTest, TheRetreatsClearEndIsNotSteppedAndChangesNothingThatCounts) {
  const scene::Scene s = Interlock();
  const PushResult fast = Push(s, {10, 2, 10, 19});
  PushConfig every_step = DefaultPushConfig();
  every_step.retreat_clearance_m = 0.0;
  const PushResult slow = Push(s, {10, 2, 10, 19}, every_step);
  ASSERT_TRUE(fast.valid_i && slow.valid_i);
  // the hand is 2 cm clear of everything well before the top of the 12.5 cm retreat
  EXPECT_GT(fast.retreat_skipped_s, 0.2);
  EXPECT_EQ(slow.retreat_skipped_s, 0.0);
  EXPECT_LT(fast.simulated_s, slow.simulated_s);
  EXPECT_EQ(fast.valid_e, slow.valid_e);
  EXPECT_EQ(fast.valid_c, slow.valid_c);
  EXPECT_LE(perception::ImageDifferenceL2(fast.objects_after, slow.objects_after), fast.epsilon);
  EXPECT_EQ(fast.q_after, slow.q_after);
}

TEST_F(PushTest, PushThroughEmptySpaceChangesNothing) {
  const scene::Scene s = Interlock();
  const PushResult r = Push(s, {0, 0, 0, 5});  // along x = 0.40, far from the lattice
  ASSERT_TRUE(r.valid_i) << r.reason_i;
  EXPECT_FALSE(r.valid_e);
  // the scene starts at rest, so what the robot does not touch stays exactly where it was
  EXPECT_EQ(r.objects_l2, 0.0);
  EXPECT_EQ(r.bin_l2, 0.0);
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    EXPECT_LE((r.scene_after.blocks[i].p_WB - s.blocks[i].p_WB).norm(), 1e-6) << s.blocks[i].name;
  }
  // started awake, settling may flip a pixel or two at a block's edge, never more than epsilon allows
  PushConfig awake = DefaultPushConfig();
  awake.scene_starts_at_rest = false;
  const PushResult w = Push(s, {0, 0, 0, 5}, awake);
  EXPECT_FALSE(w.valid_e);
  EXPECT_LE(w.objects_l2, w.epsilon);
  EXPECT_TRUE(r.valid_c);
  EXPECT_FALSE(r.valid());
  EXPECT_FALSE(r.reason_e.empty());
}

TEST_F(PushTest, PushIntoAWallIsCaughtByTheBinImage) {
  scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  scene::Scene one = scene::GenerateUniform(1, 0, scene::DefaultGeneratorConfig());
  one.blocks[0].set_X_WB(PoseFromXyzYaw({0.50, 0.14, 0.025}, 0.0));
  s.blocks = one.blocks;
  // the fingers stop at y = 0.15 + 0.011: the block is driven 2 cm into the y-max wall
  const PushResult r = Push(s, {10, 23, 10, 30});
  ASSERT_TRUE(r.valid_i) << r.reason_i;
  EXPECT_TRUE(r.valid_e);
  EXPECT_FALSE(r.valid_c);
  EXPECT_GT(r.bin_l2, r.epsilon);
  EXPECT_NE(r.reason_c.find("wall"), std::string::npos);
  // the scene is put back as it was before the push
  EXPECT_TRUE(r.scene_reset);
  EXPECT_EQ(scene::ToJson(r.scene_after).dump(), scene::ToJson(s).dump());
}

TEST_F(PushTest, PushOutOfReachHasNoMotionPlan) {
  PushConfig far = DefaultPushConfig();
  far.grid.origin_xy_m = {1.30, -0.15};  // a grid laid 1.3 m from the base: beyond the arm
  const PushResult r = Push(Interlock(), {0, 0, 5, 5}, far);
  EXPECT_FALSE(r.valid_i);
  EXPECT_NE(r.reason_i.find("no ik"), std::string::npos) << r.reason_i;
  EXPECT_FALSE(r.valid());
  EXPECT_TRUE(r.trajectory.empty());
}

TEST_F(PushTest, StartingOnTopOfABlockIsNoValidApproach) {
  const scene::Scene s = Interlock();
  // the cell nearest block_0's centre: the fingers would land on it
  const Eigen::Vector2d c = (s.blocks[0].p_WB.head<2>() - DefaultPushConfig().grid.origin_xy_m) / 0.01;
  const int i = static_cast<int>(std::lround(c.x())), j = static_cast<int>(std::lround(c.y()));
  const PushResult r = Push(s, {i, j, i, std::min(j + 5, 30)});
  EXPECT_FALSE(r.valid_i);
  EXPECT_NE(r.reason_i.find("approach"), std::string::npos) << r.reason_i;
  EXPECT_NE(r.reason_i.find("block_0"), std::string::npos) << r.reason_i;
}

TEST_F(PushTest, ExecutedPathsAreCollisionFreeAtFourTimesFinerResolutionAndWithinLimits) {
  const scene::Scene s = Interlock();
  const PushResult r = Push(s, {2, 2, 18, 28});  // diagonally through the lattice
  ASSERT_TRUE(r.valid_i) << r.reason_i;
  sim::World world(s, &model_->tree);
  const motion::MotionConfig mc = motion::DefaultMotionConfig();
  motion::RobotCollisionChecker checker(*model_, world, mc, r.transit.front());
  const double fine = mc.validity_resolution_rad / 4;
  for (size_t i = 0; i + 1 < r.transit.size(); ++i) {
    EXPECT_TRUE(checker.SegmentValid(r.transit[i], r.transit[i + 1], fine)) << "transit segment " << i;
  }
  // the approach must touch nothing until the line starts; the arm (hand and fingers aside)
  // touches nothing along the whole push
  const auto pushing = checker.MakeFilter({}, {"panda_hand", "panda_leftfinger", "panda_rightfinger"});
  const Eigen::VectorXd lo = model_->tree.LowerLimits(), hi = model_->tree.UpperLimits();
  const Eigen::VectorXd v = model_->tree.MaxVelocities();
  for (size_t i = 0; i + 1 < r.trajectory.q.size(); ++i) {
    const bool ok = checker.SegmentValid(r.trajectory.q[i], r.trajectory.q[i + 1], fine, pushing);
    EXPECT_TRUE(ok) << "segment " << i << " of " << r.trajectory.q.size();
    if (!ok) {
      for (const auto& c : checker.Contacts(r.trajectory.q[i + 1], pushing)) ADD_FAILURE() << c.body_a << " / " << c.body_b << " " << c.distance_m;
    }
    for (int k : model_->arm) {
      EXPECT_GE(r.trajectory.q[i][k], lo[k]);
      EXPECT_LE(r.trajectory.q[i][k], hi[k]);
    }
  }
  EXPECT_TRUE((r.trajectory.PeakVelocities().array() <= v.array() + 1e-9).all());
}

TEST_F(PushTest, SameInputsSameResult) {
  const scene::Scene s = Interlock();
  const PushResult a = Push(s, {10, 2, 10, 19}), b = Push(s, {10, 2, 10, 19});
  EXPECT_EQ(scene::ToJson(a.scene_after).dump(), scene::ToJson(b.scene_after).dump());
  EXPECT_EQ(a.objects_l2, b.objects_l2);
  EXPECT_EQ(a.valid(), b.valid());
  EXPECT_EQ(a.trajectory.q.size(), b.trajectory.q.size());
}

TEST_F(PushTest, OutOfGridIndicesAreClearErrors) {
  try {
    Push(Interlock(), {21, 0, 0, 0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sx = 21 is outside the grid [0, 20]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Push(Interlock(), {0, 0, 0, -1}), Error);
}

// a start configuration from which the transit needs ompl, and its push: the closed hand 1 cm
// above the floor 5 cm outside a wall, the push starting across the bin, so that the straight
// joint-space segment to above the start cell runs through the wall. the first of these
// candidates whose transit ompl plans (more than the straight start-goal pair) is taken
struct AroundTheWall {
  Eigen::VectorXd q;
  PushAction action;
};
std::optional<AroundTheWall> FindAroundTheWall(const robot::RobotModel& model, perception::Observer& observer,
                                               const scene::Scene& s) {
  const Eigen::VectorXd home = model.FullPositions(Eigen::Map<const Eigen::VectorXd>(s.robot.q_rad.data(), 7), 0.0);
  const robot::InverseKinematics ik(model.tree, model.base_link, model.tool_link);
  PushExecutor executor(model, observer, DefaultPushConfig(), motion::DefaultMotionConfig());
  for (const scene::Box& wall : s.walls) {
    // outward from the bin's centre, through this wall
    Eigen::Vector2d out = wall.p_WB.head<2>() - Eigen::Vector2d(0.5, 0.0);
    out.normalize();
    const double half = std::abs(out.x()) > 0.5 ? wall.size_m.x() / 2 : wall.size_m.y() / 2;
    const Eigen::Vector2d p = wall.p_WB.head<2>() + out * (half + 0.05);
    // the start cell across the bin from this wall
    const int i = out.x() > 0.5 ? 2 : out.x() < -0.5 ? 18 : 10, j = out.y() > 0.5 ? 4 : out.y() < -0.5 ? 26 : 15;
    for (const double yaw : {0.0, M_PI / 2}) {
      const robot::IkResult r = ik.Solve(TopDownPose({p.x(), p.y(), 0.01}, yaw), home, robot::IkOptions{});
      if (!r.success) continue;
      const PushAction action{i, j, i, j};
      const PushResult pushed = executor.Execute(s, action, r.q);
      if (pushed.valid_i && pushed.transit.size() > 2) return AroundTheWall{r.q, action};
    }
  }
  return std::nullopt;
}

// the transit is decided by motion.json's counted budget (max_validity_checks); the wall clock is
// only a safety cap (push.json transit_wall_cap_s, 60 s), and a transit it cuts is flagged and counted
TEST_F(PushTest, TheTransitIsDecidedByTheCheckBudgetAndAWallCapIsFlaggedAndCounted) {
  const scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  const std::optional<AroundTheWall> start = FindAroundTheWall(*model_, *observer_, s);
  ASSERT_TRUE(start.has_value()) << "no start whose transit needs ompl";
  auto push = [&](const PushConfig& config, const motion::MotionConfig& motion) {
    PushExecutor executor(*model_, *observer_, config, motion);
    return executor.Execute(s, start->action, start->q);
  };
  const motion::MotionConfig motion = motion::DefaultMotionConfig();
  ASSERT_GT(motion.max_validity_checks, 0);
  EXPECT_EQ(DefaultPushConfig().transit_wall_cap_s, 60.0);
  // the default: ompl plans the transit (more than the straight start-goal pair) within the budget
  const long long capped_before = WallCappedTransits();
  const PushResult planned = push(DefaultPushConfig(), motion);
  ASSERT_TRUE(planned.valid_i) << planned.reason_i;
  EXPECT_GT(planned.transit.size(), 2u);
  EXPECT_FALSE(planned.transit_wall_capped);
  EXPECT_EQ(WallCappedTransits(), capped_before);
  // motion.json's own clock (time_limit_s) does not decide the transit: the same path without it
  motion::MotionConfig no_time = motion;
  no_time.time_limit_s = 1e-9;
  const PushResult same = push(DefaultPushConfig(), no_time);
  ASSERT_TRUE(same.valid_i) << same.reason_i;
  ASSERT_EQ(same.transit.size(), planned.transit.size());
  for (size_t i = 0; i < same.transit.size(); ++i) EXPECT_EQ(same.transit[i], planned.transit[i]) << i;
  EXPECT_FALSE(same.transit_wall_capped);
  // a budget too small for any path: no transit, by the count, not by the clock
  motion::MotionConfig tiny_budget = motion;
  tiny_budget.max_validity_checks = 3;
  const PushResult counted = push(DefaultPushConfig(), tiny_budget);
  EXPECT_FALSE(counted.valid_i);
  EXPECT_NE(counted.reason_i.find("validity checks"), std::string::npos) << counted.reason_i;
  EXPECT_FALSE(counted.transit_wall_capped);
  EXPECT_EQ(WallCappedTransits(), capped_before);
  // a wall cap that cannot be met cuts the transit: flagged, counted once for the push
  PushConfig tiny_cap = DefaultPushConfig();
  tiny_cap.transit_wall_cap_s = 1e-9;
  const PushResult cut = push(tiny_cap, motion);
  EXPECT_FALSE(cut.valid_i);
  EXPECT_NE(cut.reason_i.find("time cap"), std::string::npos) << cut.reason_i;
  EXPECT_TRUE(cut.transit_wall_capped);
  EXPECT_EQ(WallCappedTransits(), capped_before + 1);
}


// --- pushes by the panda's motors (execute.json push_mode physical) ---

// a cube alone at the bin's centre, and three in a row against the y-max wall
scene::Scene OneCube(double x, double y) {
  scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  scene::Scene one = scene::GenerateUniform(1, 0, scene::DefaultGeneratorConfig());
  one.blocks[0].set_X_WB(PoseFromXyzYaw({x, y, 0.025}, 0.0));
  s.blocks = one.blocks;
  return s;
}

// one free 1 kg cube needs about 10 N to slide (friction 1): under the panda's 20 N it moves
TEST_F(PushTest, APhysicalPushMovesAFreeCubeUnderTheForceLimit) {
  const scene::Scene s = OneCube(0.50, 0.0);
  const PushResult r = Push(s, {10, 9, 10, 19}, DefaultPushConfig(), execute::ExecutionMode::kPhysical);
  EXPECT_FALSE(r.force_limited) << r.force_limit_reason;
  EXPECT_TRUE(r.valid_i) << r.reason_i;
  EXPECT_TRUE(r.valid_e) << r.reason_e;
  EXPECT_TRUE(r.valid());
  EXPECT_GT(r.scene_after.blocks[0].p_WB.y(), s.blocks[0].p_WB.y() + 0.02);
}

// three cubes in a row pressed against the wall: pushing them into it passes 20 N, the push stops
// and is invalid with reason "force limit"; the same push run kinematically drives them on
TEST_F(PushTest, APhysicalPushIntoARowPressedAgainstAWallStopsAtTheForceLimit) {
  scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  scene::Scene three = scene::GenerateUniform(3, 0, scene::DefaultGeneratorConfig());
  for (int i = 0; i < 3; ++i) three.blocks[i].set_X_WB(PoseFromXyzYaw({0.50, 0.1245 - 0.0505 * i, 0.025}, 0.0));
  s.blocks = three.blocks;
  const PushResult r = Push(s, {10, 5, 10, 25}, DefaultPushConfig(), execute::ExecutionMode::kPhysical);
  EXPECT_TRUE(r.force_limited);
  EXPECT_FALSE(r.valid_i);
  EXPECT_EQ(r.reason_i.rfind("force limit: ", 0), 0u) << r.reason_i;
  EXPECT_FALSE(r.valid());
  const PushResult k = Push(s, {10, 5, 10, 25}, DefaultPushConfig(), execute::ExecutionMode::kKinematic);
  EXPECT_FALSE(k.force_limited);
  EXPECT_TRUE(k.valid_i) << k.reason_i;
}

}  // namespace
}  // namespace pushtamp::push
