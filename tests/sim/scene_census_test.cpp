#include "engine/sim/scene_census.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/rotation.h"
#include "engine/scene/scene_generators.h"

namespace pushtamp::sim {
namespace {

scene::Box CensusCube(int i, const Eigen::Vector3d& p, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  const scene::GeneratorConfig c = scene::DefaultGeneratorConfig();
  scene::Box b;
  b.name = "block_" + std::to_string(i);
  b.size_m = Eigen::Vector3d::Constant(c.block_edge_m);
  b.mass_kg = 1.0;
  b.p_WB = p;
  b.q_WB = q;
  return b;
}

scene::Scene CensusScene(const std::vector<scene::Box>& blocks) {
  scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  s.blocks = blocks;
  return s;
}

TEST(SceneCensus, NamesTouchingStackedTiltedAndLeaningCubes) {
  // block_0 and block_1 face to face; block_2 on block_0; block_3 tilted against the x_max wall
  // (inner face at x = 0.63), its lower edge on the floor; block_4 alone. touching as physics
  // leaves cubes at rest: 0.2 mm into each other (bullet's box-box test finds no contact between
  // boxes exactly face to face)
  const double tilt = 0.3;
  const Eigen::Quaterniond q_tilt(Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()));
  // the tilted cube's corner nearest the wall 0.2 mm into it, its lowest corner on the floor
  const double h = 0.025;
  const double x3 = 0.6302 - h * (std::cos(tilt) + std::sin(tilt));
  const double z3 = h * (std::cos(tilt) + std::sin(tilt));
  const scene::Scene s = CensusScene({CensusCube(0, {0.45, 0.0, 0.025}), CensusCube(1, {0.4998, 0.0, 0.025}), CensusCube(2, {0.445, 0.0, 0.0748}),
                               CensusCube(3, {x3, 0.1, z3}, q_tilt), CensusCube(4, {0.45, -0.12, 0.025})});
  const scene::PhysicsLeft l = Census(s);
  const std::vector<std::pair<std::string, std::string>> touching = {{"block_0", "block_1"}, {"block_0", "block_2"}};
  EXPECT_EQ(l.touching, touching);
  EXPECT_EQ(l.resting_on, (std::vector<std::pair<std::string, std::string>>{{"block_2", "block_0"}}));
  EXPECT_EQ(l.tilted, std::vector<std::string>{"block_3"});
  ASSERT_EQ(l.leaning_on_wall.size(), 1u);
  EXPECT_EQ(l.leaning_on_wall[0].first, "block_3");
  EXPECT_EQ(l.leaning_on_wall[0].second, "wall_x_max");
}

// a cube exactly on another, its centre beyond the lower one's edge (held up by a neighbour, as
// the authors' 5 cubes seed 7 leave block_4 on block_0): bullet finds no point between the faces,
// the census still says it rests on it
TEST(SceneCensus, ACubeExactlyOnAnotherRestsOnItThoughBulletFindsNoPoint) {
  const scene::Scene s = CensusScene({CensusCube(0, {0.45, 0.0, 0.025}), CensusCube(1, {0.48, 0.0, 0.075})});
  const scene::PhysicsLeft l = Census(s);
  EXPECT_EQ(l.resting_on, (std::vector<std::pair<std::string, std::string>>{{"block_1", "block_0"}}));
  EXPECT_EQ(l.touching, (std::vector<std::pair<std::string, std::string>>{{"block_0", "block_1"}}));
}

TEST(SceneCensus, ApartCubesTouchNothingAndTheirGapIsTheFaceDistance) {
  const scene::Scene s = CensusScene({CensusCube(0, {0.45, 0.0, 0.025}), CensusCube(1, {0.503, 0.0, 0.025}), CensusCube(2, {0.45, -0.1, 0.025})});
  const scene::PhysicsLeft l = Census(s);
  EXPECT_TRUE(l.touching.empty());
  EXPECT_TRUE(l.tilted.empty());
  const std::vector<double> gaps = NearestGaps_m(s);
  EXPECT_NEAR(gaps[0], 0.003, 1e-9);
  EXPECT_NEAR(gaps[1], 0.003, 1e-9);
  EXPECT_NEAR(gaps[2], 0.05, 1e-9);
}

TEST(SceneCensus, ACubeOnItsSideIsFlatOnceItsAxesAreRenamed) {
  const Eigen::Quaterniond side(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  const scene::Box b = CensusCube(0, {0.5, 0.0, 0.025}, side);
  EXPECT_NEAR(TiltFromFlat_rad(b), 0.0, 1e-9);
  const scene::Box c = CanonicalCubeFrame(b);
  EXPECT_NEAR((c.q_WB * Eigen::Vector3d::UnitZ()).z(), 1.0, 1e-9);
  // the same body: every corner where it was
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner(k & 1 ? 0.025 : -0.025, k & 2 ? 0.025 : -0.025, k & 4 ? 0.025 : -0.025);
    double nearest = 1.0;
    for (int m = 0; m < 8; ++m) {
      const Eigen::Vector3d other(m & 1 ? 0.025 : -0.025, m & 2 ? 0.025 : -0.025, m & 4 ? 0.025 : -0.025);
      nearest = std::min(nearest, (b.X_WB() * corner - c.X_WB() * other).norm());
    }
    EXPECT_LT(nearest, 1e-9);
  }
  // a tilted cube keeps its tilt
  const scene::Box t = CensusCube(1, {0.5, 0.0, 0.03}, Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())));
  EXPECT_NEAR(TiltFromFlat_rad(CanonicalCubeFrame(t)), 0.2, 1e-9);
}

}  // namespace
}  // namespace pushtamp::sim
