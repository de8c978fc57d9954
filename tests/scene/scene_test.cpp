#include "engine/scene/scene.h"

#include <gtest/gtest.h>

#include "engine/common/rotation.h"

namespace pushtamp::scene {
namespace {

TEST(Scene, WallsEncloseTheInnerRectangle) {
  const BinSpec bin;
  const std::vector<Box> walls = MakeWalls(bin);
  ASSERT_EQ(walls.size(), 4u);
  // inner faces of the x walls at centre +- inner/2
  EXPECT_NEAR(walls[0].p_WB.x() + walls[0].size_m.x() / 2, 0.50 - 0.13, 1e-12);
  EXPECT_NEAR(walls[1].p_WB.x() - walls[1].size_m.x() / 2, 0.50 + 0.13, 1e-12);
  EXPECT_NEAR(walls[2].p_WB.y() + walls[2].size_m.y() / 2, -0.19, 1e-12);
  EXPECT_NEAR(walls[3].p_WB.y() - walls[3].size_m.y() / 2, 0.19, 1e-12);
  for (const Box& w : walls) {
    EXPECT_DOUBLE_EQ(w.mass_kg, 5.0);
    EXPECT_DOUBLE_EQ(w.p_WB.z(), 0.025);
  }
}

TEST(Scene, FootprintInsideBinAccountsForYaw) {
  const BinSpec bin;
  Box b;
  b.size_m = Eigen::Vector3d::Constant(0.05);
  // 0.105 from the centre in x: inside when aligned (edge at 0.13), outside at 45 degrees
  b.set_X_WB(PoseFromXyzYaw({0.605, 0.0, 0.025}, 0.0));
  EXPECT_TRUE(FootprintInsideBin(b, bin, 0.0));
  b.set_X_WB(PoseFromXyzYaw({0.605, 0.0, 0.025}, M_PI / 4));
  EXPECT_FALSE(FootprintInsideBin(b, bin, 0.0));
}

TEST(Scene, FindBlock) {
  Scene s;
  Box b;
  b.name = "block_3";
  s.blocks.push_back(b);
  EXPECT_NE(s.FindBlock("block_3"), nullptr);
  EXPECT_EQ(s.FindBlock("block_4"), nullptr);
}

}  // namespace
}  // namespace pushtamp::scene
