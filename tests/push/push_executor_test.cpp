#include "engine/push/push_executor.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/common/rotation.h"
#include "engine/perception/images.h"
#include "engine/motion/robot_collision_checker.h"
#include "engine/render/egl_context.h"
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

  PushResult Push(const scene::Scene& s, PushAction a, const PushConfig& config = DefaultPushConfig()) {
    PushExecutor executor(*model_, *observer_, config, motion::DefaultMotionConfig());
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

}  // namespace
}  // namespace pushtamp::push
