#include "engine/scene/support.h"

#include <cmath>
#include <gtest/gtest.h>

namespace pushtamp::scene {
namespace {

constexpr double kEdge = 0.05;

Box CubeAt(const std::string& name, double x, double y, double z = kEdge / 2.0) {
  Box b;
  b.name = name;
  b.size_m = Eigen::Vector3d::Constant(kEdge);
  b.mass_kg = 1.0;
  b.p_WB = Eigen::Vector3d(x, y, z);
  return b;
}

TEST(Support, ACubeFlatOnTheFloorStands) {
  const std::vector<Box> blocks{CubeAt("block_0", 0.5, 0.0), CubeAt("block_1", 0.55, 0.0)};
  EXPECT_TRUE(StandsOnWhatIsUnderIt(blocks, 0, {}));
  EXPECT_TRUE(HeldUpBy(blocks, 0, {}).empty());
}

// block_1 on block_0 with its centre 5 mm beyond block_0's edge, pressed against block_2 beside it
// on block_0 (5 cubes seed 7 of the authors' scenes before their restart check: the pair stood
// in the world that made it and fell in every fresh one): block_2 holds it up
TEST(Support, ACubeWhoseCentreIsBeyondTheEdgeOfTheCubeUnderItIsHeldUpByTheOneBeside) {
  const double z = 1.5 * kEdge;
  const std::vector<Box> blocks{CubeAt("block_0", 0.50, 0.0), CubeAt("block_1", 0.53, 0.0, z), CubeAt("block_2", 0.48, 0.0, z)};
  EXPECT_FALSE(StandsOnWhatIsUnderIt(blocks, 1, {}));
  EXPECT_EQ(HeldUpBy(blocks, 1, {}), std::vector<int>{2});
  // block_2 lies over block_0 by 3 cm of its 5: it stands
  EXPECT_TRUE(StandsOnWhatIsUnderIt(blocks, 2, {}));
  // 3 mm in from the edge, block_1 stands (margin 2 mm)
  std::vector<Box> in = blocks;
  in[1].p_WB.x() = 0.522;
  EXPECT_TRUE(StandsOnWhatIsUnderIt(in, 1, {}));
  EXPECT_TRUE(HeldUpBy(in, 1, {}).empty());
}

// a cube tilted 0.2 rad about y with one edge on the floor: its centre is beside that edge, over
// the side where the cube at -x touches it; an edge is a line, no polygon, so it stands on nothing
// by itself and that cube holds it up
TEST(Support, ACubeOnOneEdgeLeansOnItsNeighbour) {
  const double tilt_rad = 0.2;
  const double reach_m = kEdge / 2.0 * (std::cos(tilt_rad) + std::sin(tilt_rad));
  Box leaning = CubeAt("block_0", 0.50, 0.0, reach_m);  // its lowest edge on the floor
  leaning.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitY()));
  const std::vector<Box> blocks{leaning, CubeAt("block_1", 0.50 - reach_m - kEdge / 2.0 - 0.0005, 0.0),
                                CubeAt("block_2", 0.60, 0.0)};
  EXPECT_FALSE(StandsOnWhatIsUnderIt(blocks, 0, {}));
  EXPECT_EQ(HeldUpBy(blocks, 0, {}), std::vector<int>{1});
  // laid flat it stands
  std::vector<Box> flat = blocks;
  flat[0] = CubeAt("block_0", 0.50, 0.0);
  EXPECT_TRUE(StandsOnWhatIsUnderIt(flat, 0, {}));
}

// two cubes side by side under a third that bridges them: the support polygon spans both tops
TEST(Support, ACubeBridgingTwoCubesStandsOnBoth) {
  const double z = 1.5 * kEdge;
  const std::vector<Box> blocks{CubeAt("block_0", 0.475, 0.0), CubeAt("block_1", 0.525, 0.0), CubeAt("block_2", 0.50, 0.0, z)};
  EXPECT_TRUE(StandsOnWhatIsUnderIt(blocks, 2, {}));
  // without block_1 its centre is on block_0's edge
  const std::vector<Box> one{blocks[0], blocks[2]};
  EXPECT_FALSE(StandsOnWhatIsUnderIt(one, 1, {}));
}

}  // namespace
}  // namespace pushtamp::scene
