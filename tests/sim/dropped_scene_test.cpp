#include "engine/sim/dropped_scene.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::sim {
namespace {

const scene::GeneratorConfig& Config() {
  static const scene::GeneratorConfig c = scene::DefaultGeneratorConfig();
  return c;
}

TEST(DroppedScene, SameSeedSameSceneOtherSeedOtherScene) {
  const std::string a = scene::ToJson(GenerateDropped(5, 7, Config())).dump();
  EXPECT_EQ(a, scene::ToJson(GenerateDropped(5, 7, Config())).dump());
  EXPECT_NE(a, scene::ToJson(GenerateDropped(5, 8, Config())).dump());
  EXPECT_EQ(a, scene::ToJson(GenerateScene("dropped", 5, 7, Config())).dump());
}

TEST(DroppedScene, EveryCubeLiesFlatOnTheFloorInsideTheBinApartFromTheOthers) {
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    DropReport report;
    const scene::Scene s = GenerateDropped(8, seed, Config(), &report);
    ASSERT_EQ(s.blocks.size(), 8u);
    EXPECT_EQ(s.provenance.generator, "dropped");
    EXPECT_GE(report.releases, 8);
    for (const scene::Box& b : s.blocks) {
      EXPECT_DOUBLE_EQ(b.p_WB.z(), Config().block_edge_m / 2.0) << b.name;
      // only a yaw: the body z axis is the world's
      EXPECT_NEAR((b.q_WB.toRotationMatrix() * Eigen::Vector3d::UnitZ()).z(), 1.0, 1e-12) << b.name;
      EXPECT_TRUE(scene::FootprintInsideBin(b, s.bin, 0.0)) << b.name;
    }
    // the cubes rested side by side in bullet: at most its contact margin into each other
    for (size_t i = 0; i < s.blocks.size(); ++i) {
      for (size_t j = i + 1; j < s.blocks.size(); ++j) {
        EXPECT_FALSE(scene::FootprintsOverlap(s.blocks[i], s.blocks[j], -0.002)) << seed << ": " << i << "/" << j;
      }
    }
    // no wall was shoved: each within the tolerance of its nominal pose
    const scene::Scene empty = scene::EmptyScene(Config());
    ASSERT_EQ(s.walls.size(), empty.walls.size());
    for (size_t i = 0; i < s.walls.size(); ++i) {
      EXPECT_LE((s.walls[i].p_WB - empty.walls[i].p_WB).norm(), Config().drop.wall_tolerance_m) << s.walls[i].name;
    }
  }
}

TEST(DroppedScene, ACubeThatCannotLieFlatIsReleasedAgainAndTheRefusalsAreCounted) {
  // a square far narrower than a cube: every second cube lands on the first
  scene::GeneratorConfig c = Config();
  c.drop.square_m = 0.002;
  c.drop.tries_per_cube = 3;
  c.max_attempts = 2;
  DropReport report;
  try {
    GenerateDropped(2, 1, c, &report);
    FAIL() << "two cubes dropped on one spot both lay flat";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("seed 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(report.attempts, 2);
  EXPECT_EQ(report.releases, 2 * (1 + 3));
  EXPECT_EQ(report.refused_off_floor, 2 * 3);
  // one cube alone always lies flat
  EXPECT_EQ(GenerateDropped(1, 1, c).blocks.size(), 1u);
}

TEST(DroppedScene, BadArgumentsAreClearErrors) {
  EXPECT_THROW(GenerateDropped(-1, 0, Config()), Error);
  EXPECT_THROW(GenerateDropped(17, 0, Config()), Error);
  EXPECT_THROW(GenerateScene("poured", 5, 0, Config()), Error);
  EXPECT_THROW(scene::Generate("dropped", 5, 0, Config()), Error);
}

}  // namespace
}  // namespace pushtamp::sim
