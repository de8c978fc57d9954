#include "engine/tamp/bin_picking.h"

#include <cmath>
#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/tamp/tamp_test_support.h"

namespace pushtamp::tamp {
namespace {

using grasp_testing::FindTopGrasp;
using grasp_testing::GraspOffsetM;
using grasp_testing::GraspTestCube;
using grasp_testing::GraspTestScene;
using grasp_testing::GraspTestStreams;
using grasp_testing::IsGrasp;

// the objects of a scene's problem by name (blocks and their initial poses: pose_<block>)
ValuePtr ProblemValue(const BinPickingStreams& streams, const std::string& name) {
  for (const auto& [n, v] : streams.Problem().objects) {
    if (n == name) return v;
  }
  ADD_FAILURE() << "no object " << name;
  return nullptr;
}

// every grasp the grasp stream yields for a block, all its batches
std::vector<ValuePtr> YieldedGrasps(BinPickingStreams& streams, const std::string& block) {
  StreamRegistry r = streams.Registry();
  std::unique_ptr<Generator> g = r.at("sample-grasp").make({ProblemValue(streams, block)});
  std::vector<ValuePtr> out;
  for (int call = 0; call < 100 && !g->exhausted(); ++call) {
    for (const auto& tuple : g->Next()) out.push_back(tuple.at(0));
  }
  EXPECT_TRUE(g->exhausted());
  return out;
}

// the stream test-cfree-approach(block_0, its pose, grasp, block_1, its pose)
bool ApproachStreamHolds(BinPickingStreams& streams, const ValuePtr& grasp) {
  StreamRegistry r = streams.Registry();
  std::unique_ptr<Generator> t = r.at("test-cfree-approach")
                                     .make({ProblemValue(streams, "block_0"), ProblemValue(streams, "pose_block_0"), grasp,
                                            ProblemValue(streams, "block_1"), ProblemValue(streams, "pose_block_1")});
  return !t->Next().empty();
}

// block_1 2 mm off block_0's +x face, beside the corner that a hand turned +0.1 rad turns into it
// (tests/tamp/grasp_sweep_test.cpp: the geometry)
scene::Scene NeighbourByTheTurningCorner(double neighbour_x = 0.552) {
  return GraspTestScene({GraspTestCube(0, 0.50, 0.0), GraspTestCube(1, neighbour_x, -0.025)});
}

TEST(BinPicking, TheGraspCheckRejectsAHandTurnedTowardsANeighbourTwoMillimetresFromTheTurningCorner) {
  const scene::Scene s = NeighbourByTheTurningCorner();
  const auto streams = GraspTestStreams(s, DefaultTampConfig());
  const Eigen::Isometry3d X_WB = s.blocks[0].X_WB();
  for (int k : {0, 2}) {
    EXPECT_FALSE(streams->GraspClears(0, X_WB, *FindTopGrasp(*streams, k, 0.1, 0.0), s.blocks[1])) << k;
    EXPECT_TRUE(streams->GraspClears(0, X_WB, *FindTopGrasp(*streams, k, 0.0, 0.0), s.blocks[1])) << k;
    EXPECT_TRUE(streams->GraspClears(0, X_WB, *FindTopGrasp(*streams, k, -0.1, 0.0), s.blocks[1])) << k;
  }
  // a clearance of 0 still rejects it: the corner goes 0.4 mm into block_1
  TampConfig touching = DefaultTampConfig();
  touching.grasp_sweep_clearance_m = 0.0;
  const auto zero = GraspTestStreams(s, touching);
  EXPECT_FALSE(zero->GraspClears(0, X_WB, *FindTopGrasp(*zero, 0, 0.1, 0.0), s.blocks[1]));
}

// a cube resting on another (the authors' scenes leave them so): the fingers closing on the top
// cube are above the one under it, which they clear though the footprints overlap; the same cube
// beside it on the floor is in the fingers' way, and a cube on top of a grasped one still is
TEST(BinPicking, TheFingersOfAGraspOnACubeOnAnotherClearTheCubeUnderIt) {
  scene::Box top = GraspTestCube(0, 0.50, 0.0, 0.5);
  top.p_WB.z() = 0.0749;
  const scene::Box under = GraspTestCube(1, 0.51, 0.01);
  const scene::Scene s = GraspTestScene({top, under});
  const auto streams = GraspTestStreams(s, DefaultTampConfig());
  scene::Box beside = under;
  beside.p_WB.z() = top.p_WB.z();
  for (int k = 0; k < 4; ++k) {
    const Eigen::Isometry3d X_TB = *FindTopGrasp(*streams, k, 0.0, 0.0);
    EXPECT_TRUE(streams->GraspClears(0, top.X_WB(), X_TB, under)) << k;
    EXPECT_FALSE(streams->GraspClears(0, top.X_WB(), X_TB, beside)) << k;
    EXPECT_FALSE(streams->GraspClears(1, under.X_WB(), *FindTopGrasp(*streams, k, 0.0, 0.0), top)) << k;
  }
}

TEST(BinPicking, TheApproachStreamExcludesTheTurnedGraspWhileTheNeighbourIsThere) {
  // every grasp the stream yields (nothing left out as dominated) through the approach test
  // against block_1: the turned centred grasps with the pads on the y faces fail it, and pass
  // with block_1 2 cm further off
  TampConfig all = DefaultTampConfig();
  all.grasp_prune_dominated = false;
  for (double neighbour_x : {0.552, 0.572}) {
    const auto streams = GraspTestStreams(NeighbourByTheTurningCorner(neighbour_x), all);
    const std::vector<ValuePtr> grasps = YieldedGrasps(*streams, "block_0");
    EXPECT_EQ(grasps.size(), 84u);
    int turned = 0, other_way = 0, square = 0;
    for (const ValuePtr& g : grasps) {
      const bool holds = ApproachStreamHolds(*streams, g);
      for (int k : {0, 2}) {
        if (IsGrasp(g->X, k, 0.1, 0.0)) turned += 1 + 10 * holds;
        if (IsGrasp(g->X, k, -0.1, 0.0)) other_way += 1 + 10 * holds;
        if (IsGrasp(g->X, k, 0.0, 0.0)) square += 1 + 10 * holds;
      }
    }
    // each: 2 grasps yielded, times 11 where the test holds
    EXPECT_EQ(turned, neighbour_x < 0.56 ? 2 : 22) << neighbour_x;
    EXPECT_EQ(other_way, 22) << neighbour_x;
    EXPECT_EQ(square, 22) << neighbour_x;
  }
}

TEST(BinPicking, TheIkStreamRejectsAHandThatTurnsTheCubeIntoAWall) {
  // block_0 2 mm from the +x wall (inner face at x = 0.63): a turn either way moves a corner
  // 2.4 mm out through that face. the ik stream's wall test (the cheap one) rejects the turned
  // grasps with the pads on the y faces, not the square one
  const scene::Scene s = GraspTestScene({GraspTestCube(0, 0.603, 0.0)});
  ASSERT_NEAR(s.walls[1].p_WB.x() - s.walls[1].size_m.x() / 2.0, 0.63, 1e-9);
  const auto streams = GraspTestStreams(s, DefaultTampConfig());
  StreamRegistry r = streams->Registry();
  auto ik = [&](const Eigen::Isometry3d& X_TB) {
    Value g;
    g.kind = Value::Kind::kGrasp;
    g.name = "block_0";
    g.block = 0;
    g.X = X_TB;
    g.finger_m = streams->finger_opening_m();
    std::unique_ptr<Generator> gen = r.at("inverse-kinematics")
                                         .make({ProblemValue(*streams, "block_0"), ProblemValue(*streams, "pose_block_0"),
                                                std::make_shared<const Value>(g)});
    return !gen->Next().empty();
  };
  EXPECT_TRUE(ik(*FindTopGrasp(*streams, 0, 0.0, 0.0)));
  EXPECT_FALSE(ik(*FindTopGrasp(*streams, 0, 0.1, 0.0)));
  EXPECT_FALSE(ik(*FindTopGrasp(*streams, 0, -0.1, 0.0)));
  EXPECT_FALSE(streams->GraspClears(0, s.blocks[0].X_WB(), *FindTopGrasp(*streams, 0, 0.1, 0.0), s.walls[1]));
  // the grasp stream (dominated ones left out, as in tamp.json) yields no turned grasp of it
  for (const ValuePtr& g : YieldedGrasps(*streams, "block_0")) {
    for (int k : {0, 2}) EXPECT_FALSE(IsGrasp(g->X, k, 0.1, 0.0) || IsGrasp(g->X, k, -0.1, 0.0));
  }
}

TEST(BinPicking, GraspsWithLessPadOnTheFaceThanTheMinimumAreNotSampled) {
  // a 2 cm offset leaves 16 mm of the 22 mm pad on the 5 cm face (1.5 cm: 21 mm)
  const scene::Scene s = GraspTestScene({GraspTestCube(0, 0.50, 0.0)});
  auto offsets_yielded = [&](double min_overlap_m) {
    TampConfig c = DefaultTampConfig();
    c.grasp_prune_dominated = false;
    c.min_pad_overlap_m = min_overlap_m;
    const auto streams = GraspTestStreams(s, c);
    EXPECT_EQ(streams->PadsOnFace(0, *FindTopGrasp(*streams, 0, 0.0, 0.02)), min_overlap_m <= 0.016);
    EXPECT_EQ(streams->PadsOnFace(0, *FindTopGrasp(*streams, 0, 0.0, 0.015)), min_overlap_m <= 0.021);
    std::map<double, int> count;
    for (const ValuePtr& g : YieldedGrasps(*streams, "block_0")) ++count[std::round(GraspOffsetM(g->X) * 1000.0)];
    return count;
  };
  const std::map<double, int> above = offsets_yielded(0.017), below = offsets_yielded(0.015);
  EXPECT_EQ(above.count(20.0) + above.count(-20.0), 0u);
  EXPECT_EQ(above.at(15.0), 12);  // 4 hand turns x 3 yaws
  EXPECT_EQ(below.at(20.0), 12);
  EXPECT_EQ(below.at(-20.0), 12);
  // more than the pad's width: no grasp at all
  EXPECT_TRUE(offsets_yielded(0.023).empty());
}

// a grasp of block_0 by hand: hand turn k, centred, square, with the given peel (cube frame)
ValuePtr HandMadeGrasp(const BinPickingStreams& streams, int k, const Eigen::Vector2d& peel_B_m) {
  Value g;
  g.kind = Value::Kind::kGrasp;
  g.name = "block_0";
  g.block = 0;
  g.X = *FindTopGrasp(streams, k, 0.0, 0.0);
  g.finger_m = streams.finger_opening_m();
  g.peel_B_m = peel_B_m;
  return std::make_shared<const Value>(g);
}

// block_1 face to face with block_0's +x face (gap 0, as physics leaves the authors' cubes): a
// lift straight up would drag it (docs/tamp.md: the lift rule). every grasp the stream yields
// slides block_0 away from it first; a grasp that does not peel fails the approach test, and
// passes it with the rule off
TEST(BinPicking, ACubePressedOnOneSideIsOnlyGraspedWithAPeelAwayFromItsNeighbour) {
  const scene::Scene s = GraspTestScene({GraspTestCube(0, 0.50, 0.0), GraspTestCube(1, 0.55, 0.0)});
  const auto streams = GraspTestStreams(s, DefaultTampConfig());
  const std::vector<ValuePtr> grasps = YieldedGrasps(*streams, "block_0");
  ASSERT_FALSE(grasps.empty());
  int holding = 0;
  for (const ValuePtr& g : grasps) {
    EXPECT_NEAR(g->peel_B_m.norm(), 0.002, 1e-12);
    EXPECT_LT(g->peel_B_m.x(), -1e-3) << "a peel opens the gap to block_1";
    holding += ApproachStreamHolds(*streams, g);
  }
  EXPECT_GT(holding, 0);
  EXPECT_FALSE(ApproachStreamHolds(*streams, HandMadeGrasp(*streams, 0, Eigen::Vector2d::Zero())));
  EXPECT_TRUE(ApproachStreamHolds(*streams, HandMadeGrasp(*streams, 0, Eigen::Vector2d(-0.002, 0.0))));
  // a peel sideways leaves the gap closed: it would drag block_1 along
  EXPECT_FALSE(ApproachStreamHolds(*streams, HandMadeGrasp(*streams, 0, Eigen::Vector2d(0.0, 0.002))));
  // an estimate from depth may put the pair 1 mm into each other (real cubes touch at most): the
  // overlap counts as touching, and the same peel frees it
  const scene::Scene overlapping = GraspTestScene({GraspTestCube(0, 0.50, 0.0), GraspTestCube(1, 0.549, 0.0)});
  const auto estimated = GraspTestStreams(overlapping, DefaultTampConfig());
  EXPECT_TRUE(ApproachStreamHolds(*estimated, HandMadeGrasp(*estimated, 0, Eigen::Vector2d(-0.002, 0.0))));
  EXPECT_TRUE(ApproachStreamHolds(*estimated, HandMadeGrasp(*estimated, 0, Eigen::Vector2d(-0.0014, 0.0014))));
  EXPECT_FALSE(ApproachStreamHolds(*estimated, HandMadeGrasp(*estimated, 0, Eigen::Vector2d::Zero())));
  TampConfig off = DefaultTampConfig();
  off.lift_press_gap_m = 0.0;
  const auto no_rule = GraspTestStreams(s, off);
  for (const ValuePtr& g : YieldedGrasps(*no_rule, "block_0")) EXPECT_EQ(g->peel_B_m, Eigen::Vector2d::Zero());
  EXPECT_TRUE(ApproachStreamHolds(*no_rule, HandMadeGrasp(*no_rule, 0, Eigen::Vector2d::Zero())));
}

// block_0 pressed between block_1 (+x) and block_2 (-x): no slide frees it of both, so its grasps
// come with a peel toward each; the one toward block_1 fails the test against block_1
TEST(BinPicking, ACubeBetweenTwoPressedNeighboursGetsAPeelTowardEachSide) {
  const scene::Scene s =
      GraspTestScene({GraspTestCube(0, 0.50, 0.0), GraspTestCube(1, 0.55, 0.0), GraspTestCube(2, 0.45, 0.0)});
  const auto streams = GraspTestStreams(s, DefaultTampConfig());
  int toward_plus = 0, toward_minus = 0;
  for (const ValuePtr& g : YieldedGrasps(*streams, "block_0")) {
    if (g->peel_B_m.x() > 1e-3) {
      ++toward_plus;
      EXPECT_FALSE(ApproachStreamHolds(*streams, g));
    } else if (g->peel_B_m.x() < -1e-3) {
      ++toward_minus;
    } else {
      ADD_FAILURE() << "a peel that frees neither neighbour";
    }
  }
  EXPECT_GT(toward_plus, 0);
  EXPECT_EQ(toward_plus, toward_minus);
}

// the hand above the fingers (20 cm along the closing axis) reaches a cube standing on another
// 6 cm off the grasped cube's face, which the fingers clear; the same cube on the floor is below it
TEST(BinPicking, TheHandAboveTheFingersMeetsACubeStandingOnAnother) {
  scene::Box stacked = GraspTestCube(1, 0.50, 0.085);
  stacked.p_WB.z() = 0.075;
  const scene::Box on_floor = GraspTestCube(1, 0.50, 0.085);
  const scene::Scene s = GraspTestScene({GraspTestCube(0, 0.50, 0.0)});
  const auto streams = GraspTestStreams(s, DefaultTampConfig());
  const Eigen::Isometry3d X_WB = s.blocks[0].X_WB();
  for (int k : {0, 2}) {
    EXPECT_FALSE(streams->GraspClears(0, X_WB, *FindTopGrasp(*streams, k, 0.0, 0.0), stacked)) << k;
    EXPECT_TRUE(streams->GraspClears(0, X_WB, *FindTopGrasp(*streams, k, 0.0, 0.0), on_floor)) << k;
  }
  // the hand turned a quarter (its length along x) misses it
  EXPECT_TRUE(streams->GraspClears(0, X_WB, *FindTopGrasp(*streams, 1, 0.0, 0.0), stacked));
}

// block_1 on block_2 with its centre 5 mm beyond block_2's edge, pressed against block_0 beside it
// on block_2 (scene/support.h: block_0 holds it up): no pick of block_0 passes the approach test
// against block_1 while block_1 is in the bin, so block_1 goes first; without the support test
// some do (block_1 would fall when block_0 leaves: 5 cubes seed 7, docs/tamp.md)
TEST(BinPicking, ACubeHeldUpByItsNeighbourGoesBeforeIt) {
  const double z = 0.075;
  scene::Box beside = GraspTestCube(0, 0.48, 0.0);
  beside.p_WB.z() = z;
  scene::Box overhanging = GraspTestCube(1, 0.53, 0.0);
  overhanging.p_WB.z() = z;
  const scene::Scene s = GraspTestScene({beside, overhanging, GraspTestCube(2, 0.50, 0.0)});
  const auto streams = GraspTestStreams(s, DefaultTampConfig());
  const std::vector<ValuePtr> grasps = YieldedGrasps(*streams, "block_0");
  ASSERT_FALSE(grasps.empty());
  for (const ValuePtr& g : grasps) EXPECT_FALSE(ApproachStreamHolds(*streams, g));
  TampConfig off = DefaultTampConfig();
  off.support_test = false;
  const auto without = GraspTestStreams(s, off);
  int holding = 0;
  for (const ValuePtr& g : YieldedGrasps(*without, "block_0")) holding += ApproachStreamHolds(*without, g);
  EXPECT_GT(holding, 0);
  // the solve says why
  bool noted = false;
  for (const std::string& n : streams->notes()) noted |= n.find("block_1 does not stand on what is under it: held up by block_0") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(BinPicking, TheStreamsRefuseABlockThatIsNotABox) {
  // the grasp and placement streams know a cube's faces only (issue 29): a cylinder is refused,
  // not grasped as the cube of its bounding box
  scene::Scene s = GraspTestScene({GraspTestCube(0, 0.45, 0.0), GraspTestCube(1, 0.55, 0.0)});
  scene::SetCylinder(s.blocks[1], 0.025, 0.05);
  try {
    GraspTestStreams(s, DefaultTampConfig());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "tamp: block 'block_1' is a cylinder; the grasp and placement streams handle boxes only");
  }
}

}  // namespace
}  // namespace pushtamp::tamp
