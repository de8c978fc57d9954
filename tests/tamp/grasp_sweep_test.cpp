#include "engine/tamp/grasp_sweep.h"

#include <cmath>
#include <limits>
#include <gtest/gtest.h>

#include "tests/tamp/tamp_test_support.h"

namespace pushtamp::tamp {
namespace {

using grasp_testing::FindTopGrasp;
using grasp_testing::GraspTestCube;
using grasp_testing::GraspTestScene;
using grasp_testing::GraspTestStreams;

// how far a point lies outside a box's footprint (0 inside)
double SweepTestDistanceM(const scene::Box& box, const Eigen::Vector2d& p_W) {
  const Eigen::Matrix2d R = box.q_WB.toRotationMatrix().topLeftCorner<2, 2>();
  const Eigen::Vector2d p_B = R.transpose() * (p_W - box.p_WB.head<2>());
  const Eigen::Vector2d out = (p_B.cwiseAbs() - box.size_m.head<2>() / 2.0).cwiseMax(0.0);
  return out.norm();
}

double SweepTestNearestM(const std::vector<scene::Box>& boxes, const Eigen::Vector2d& p_W) {
  double d = std::numeric_limits<double>::infinity();
  for (const scene::Box& b : boxes) d = std::min(d, SweepTestDistanceM(b, p_W));
  return d;
}

// block_0 square to the world at (0.50, 0); block_1 beside its +x face with a 2 mm gap, covering
// y -0.05..0: block_0's corner (+x, -y) is 2 mm from it. a hand turned +0.1 rad turns block_0
// counter-clockwise while closing, and that corner moves 2.4 mm out through the +x face
struct TurnedHandScene {
  scene::Box cube = GraspTestCube(0, 0.50, 0.0);
  scene::Box neighbour = GraspTestCube(1, 0.552, -0.025);
  scene::Scene scene = GraspTestScene({cube, neighbour});
};

TEST(GraspSweep, TheTurnIsTheHandsAngleFromTheNearestFaceAxis) {
  const TurnedHandScene t;
  const auto streams = GraspTestStreams(t.scene, DefaultTampConfig());
  int turned = 0;
  for (const Eigen::Isometry3d& X_TB : streams->TopGrasps()) {
    const double turn = GraspTurnRad(X_TB);
    EXPECT_TRUE(std::abs(turn) < 1e-9 || std::abs(std::abs(turn) - 0.1) < 1e-9) << turn;
    turned += std::abs(turn) > 0.05;
  }
  EXPECT_EQ(turned, 2 * 4 * 7);  // yaws +-0.1 x 4 hand turns x 7 offsets (tamp.json)
}

TEST(GraspSweep, AHandTurnedTowardsANeighbourTwoMillimetresFromTheTurningCornerIsRejected) {
  const TurnedHandScene t;
  const auto streams = GraspTestStreams(t.scene, DefaultTampConfig());
  const Eigen::Isometry3d X_WB = t.cube.X_WB();
  const double clearance_m = 0.001;
  for (int k : {0, 2}) {  // the pads on the y faces: the open fingers clear block_1 at every turn
    const auto turned = FindTopGrasp(*streams, k, 0.1, 0.0);
    const auto square = FindTopGrasp(*streams, k, 0.0, 0.0);
    const auto other_way = FindTopGrasp(*streams, k, -0.1, 0.0);
    ASSERT_TRUE(turned && square && other_way);
    EXPECT_FALSE(GraspSweepClears(t.cube.size_m, X_WB, *turned, streams->pads(), t.neighbour, clearance_m)) << k;
    // square to the cube nothing turns; turned the other way that corner moves in
    EXPECT_TRUE(GraspSweepClears(t.cube.size_m, X_WB, *square, streams->pads(), t.neighbour, clearance_m)) << k;
    EXPECT_TRUE(GraspSweepClears(t.cube.size_m, X_WB, *other_way, streams->pads(), t.neighbour, clearance_m)) << k;
    // the same turned grasp without that neighbour there (moved 2 cm further off)
    const scene::Box away = GraspTestCube(1, 0.572, -0.025);
    EXPECT_TRUE(GraspSweepClears(t.cube.size_m, X_WB, *turned, streams->pads(), away, clearance_m)) << k;
    // and the open fingers alone (the test before the sweep) do not see it
    for (const scene::Box& f : streams->FingerBoxes(X_WB, *turned)) {
      EXPECT_FALSE(scene::FootprintsOverlap(f, t.neighbour, DefaultTampConfig().finger_clearance_m));
    }
  }
}

TEST(GraspSweep, TheSweptFootprintsHoldEveryTurnOfTheCornersAndThePadsTravel) {
  const TurnedHandScene t;
  const auto streams = GraspTestStreams(t.scene, DefaultTampConfig());
  const Eigen::Isometry3d X_WB = t.cube.X_WB();
  const auto turned = FindTopGrasp(*streams, 0, 0.1, 0.0);
  ASSERT_TRUE(turned);
  const std::vector<scene::Box> swept = GraspSweptFootprints(t.cube.size_m, X_WB, *turned, streams->pads());
  // every corner at every turn 0..0.1 rad lies within the listed step of a listed footprint
  for (int i = 0; i <= 1000; ++i) {
    const double turn = 0.1 * i / 1000.0;
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) {
        const Eigen::Vector2d corner =
            t.cube.p_WB.head<2>() + Eigen::Rotation2Dd(turn) * Eigen::Vector2d(sx * 0.025, sy * 0.025);
        EXPECT_LE(SweepTestNearestM(swept, corner), kGraspSweepStepM + 1e-12) << turn;
      }
    }
  }
  // the pads travel in to the faces: a point 0.5 mm off a squeezed face, under a pad, is swept
  // (the open fingers, 5 mm off the faces, do not cover it)
  const auto square = FindTopGrasp(*streams, 0, 0.0, 0.0);
  ASSERT_TRUE(square);
  const std::vector<scene::Box> pads = GraspSweptFootprints(t.cube.size_m, X_WB, *square, streams->pads());
  EXPECT_EQ(pads.size(), streams->pads().size());  // square to the cube: the pads only
  for (double y : {0.0255, -0.0255}) {
    EXPECT_EQ(SweepTestNearestM(pads, Eigen::Vector2d(0.50, y)), 0.0) << y;
    EXPECT_GT(SweepTestNearestM(streams->FingerBoxes(X_WB, *square), Eigen::Vector2d(0.50, y)), 0.004) << y;
  }
}

TEST(GraspSweep, ThePadOverlapIsTheFaceUnderThePad) {
  const TurnedHandScene t;
  const auto streams = GraspTestStreams(t.scene, DefaultTampConfig());
  const Eigen::Vector3d size = t.cube.size_m;
  // the urdf's pads are 22 mm across; a 2 cm offset on the 5 cm face leaves 16 mm on it, turned or not
  const std::pair<double, double> cases[] = {{0.0, 0.022}, {0.015, 0.021}, {-0.02, 0.016}, {0.02, 0.016}};
  for (const auto& [offset, overlap] : cases) {
    for (double turn : {0.0, 0.1, -0.1}) {
      const auto g = FindTopGrasp(*streams, 1, turn, offset);
      ASSERT_TRUE(g) << offset << " " << turn;
      EXPECT_NEAR(GraspPadOverlapM(size, *g, streams->pads()), overlap, 1e-9) << offset << " " << turn;
    }
  }
  // a pad off the face holds nothing; without pads nothing limits the grasp
  Eigen::Isometry3d X_BT = FindTopGrasp(*streams, 0, 0.0, 0.0)->inverse();
  X_BT.translation() = Eigen::Vector3d(0.04, 0.0, 0.0);
  EXPECT_EQ(GraspPadOverlapM(size, X_BT.inverse(), streams->pads()), 0.0);
  EXPECT_TRUE(std::isinf(GraspPadOverlapM(size, X_BT.inverse(), {})));
}

}  // namespace
}  // namespace pushtamp::tamp
