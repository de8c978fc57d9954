#include "engine/sim/authors_scene.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/scene/scene_json.h"
#include "engine/sim/dropped_scene.h"
#include "engine/sim/scene_census.h"
#include "engine/sim/world.h"

namespace pushtamp::sim {
namespace {

const scene::GeneratorConfig& AuthorsConfig() {
  static const scene::GeneratorConfig c = scene::DefaultGeneratorConfig();
  return c;
}

bool Has(const std::vector<std::pair<std::string, std::string>>& pairs, const std::string& a, const std::string& b) {
  for (const auto& p : pairs) {
    if (p == std::make_pair(a, b)) return true;
  }
  return false;
}

TEST(AuthorsScene, SameSeedSameSceneOtherSeedOtherScene) {
  const std::string a = scene::ToJson(GenerateAuthors(6, 3, AuthorsConfig())).dump();
  EXPECT_EQ(a, scene::ToJson(GenerateAuthors(6, 3, AuthorsConfig())).dump());
  EXPECT_NE(a, scene::ToJson(GenerateAuthors(6, 4, AuthorsConfig())).dump());
  EXPECT_EQ(a, scene::ToJson(GenerateScene("authors", 6, 3, AuthorsConfig())).dump());
}

TEST(AuthorsScene, TheSpawnsOverlapAndNothingIsRedrawn) {
  // the spawns, as the authors drew them: in the centred 0.10 m square, 5 mm above rest, and
  // at 8 cubes some of them inside each other
  int overlapping = 0;
  std::vector<scene::Box> spawns;
  for (int i = 0; i < 8; ++i) spawns.push_back(scene::AuthorsSpawn(i, 0, AuthorsConfig()));
  for (size_t i = 0; i < spawns.size(); ++i) {
    const scene::Box& b = spawns[i];
    EXPECT_LE(std::abs(b.p_WB.x() - 0.50), 0.05);
    EXPECT_LE(std::abs(b.p_WB.y()), 0.05);
    EXPECT_DOUBLE_EQ(b.p_WB.z(), 0.030);
    for (size_t j = i + 1; j < spawns.size(); ++j) overlapping += scene::FootprintsOverlap(b, spawns[j], 0.0) ? 1 : 0;
  }
  EXPECT_GT(overlapping, 0);
  // the scene keeps every cube, pushed apart but near the centre: none flung out of the bin
  const scene::Scene s = GenerateAuthors(8, 0, AuthorsConfig());
  ASSERT_EQ(s.blocks.size(), 8u);
  for (const scene::Box& b : s.blocks) {
    EXPECT_TRUE(scene::FootprintInsideBin(b, s.bin, 0.0)) << b.name;
    EXPECT_LT((b.p_WB.head<2>() - s.bin.center_xy_m).norm(), 0.15) << b.name;
  }
  ASSERT_TRUE(s.provenance.physics_left.has_value());
  EXPECT_TRUE(s.provenance.physics_left->settled);
}

// pinned: what physics leaves for these seeds (found by scanning seeds 0-29)
TEST(AuthorsScene, SeedZeroOfFourLeavesATouchingPairAndSevenACubeOnAnother) {
  const scene::Scene touching = GenerateAuthors(4, 0, AuthorsConfig());
  const scene::PhysicsLeft& t = *touching.provenance.physics_left;
  EXPECT_TRUE(Has(t.touching, "block_0", "block_3"));
  EXPECT_TRUE(t.resting_on.empty());
  // touching: face to face, within bullet's contact margin
  EXPECT_LT(NearestGaps_m(touching)[0], 0.0015);

  const scene::Scene stacked = GenerateAuthors(4, 7, AuthorsConfig());
  const scene::PhysicsLeft& k = *stacked.provenance.physics_left;
  EXPECT_TRUE(Has(k.resting_on, "block_2", "block_0"));
  EXPECT_TRUE(Has(k.touching, "block_0", "block_2"));
  EXPECT_NEAR(stacked.FindBlock("block_2")->p_WB.z(), 0.075, 0.002);
  // the record survives the scene file
  const scene::Scene back = scene::FromJson(scene::ToJson(stacked), "stacked.json");
  ASSERT_TRUE(back.provenance.physics_left.has_value());
  EXPECT_EQ(back.provenance.physics_left->resting_on, k.resting_on);
  EXPECT_EQ(back.provenance.physics_left->touching, k.touching);
}

TEST(AuthorsScene, BulletsDefaultDepenetrationFlingsOverlappingCubesOutOfTheBin) {
  // why the fall pushes overlaps apart by split impulse (fall_split_impulse_depth_m 0): with
  // bullet's default 4 cm, the contact solver's velocity sends cubes far out of the 0.10 m square
  scene::GeneratorConfig c = AuthorsConfig();
  c.authors.fall_split_impulse_depth_m = 0.04;
  c.authors.settle_max_s = 0.0;
  double farthest_m = 0.0;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    for (const scene::Box& b : GenerateAuthors(8, seed, c).blocks) {
      farthest_m = std::max(farthest_m, (b.p_WB.head<2>() - c.bin.center_xy_m).norm());
    }
  }
  EXPECT_GT(farthest_m, 0.25);
}

// the largest move of any cube over 2 s of physics in a fresh world built from the scene
double LargestMoveInAFreshWorld_m(const scene::Scene& s) {
  World world(s, nullptr);
  world.Step(480);
  scene::Scene after = s;
  world.ReadBack(after);
  double moved_m = 0.0;
  for (size_t i = 0; i < s.blocks.size(); ++i) moved_m = std::max(moved_m, (after.blocks[i].p_WB - s.blocks[i].p_WB).norm());
  return moved_m;
}

// 5 cubes seed 7 settled with block_4 on block_0, its centre beyond block_0's edge, pressed against
// block_2: it stood in the world that settled it and fell (58 mm) in every world built from the
// poses, so every plan on it failed. the restart settles it again in a fresh world: what the scene
// holds stays where it is when loaded
TEST(AuthorsScene, AScenesCubesStayWhereTheyAreInAFreshWorld) {
  const scene::Scene s = GenerateAuthors(5, 7, AuthorsConfig());
  ASSERT_TRUE(s.provenance.physics_left);
  EXPECT_GE(s.provenance.physics_left->restarts, 1);
  EXPECT_LT(LargestMoveInAFreshWorld_m(s), 0.001);
  scene::GeneratorConfig no_restart = AuthorsConfig();
  no_restart.authors.restart_settles = 0;
  const scene::Scene held_by_history = GenerateAuthors(5, 7, no_restart);
  EXPECT_EQ(held_by_history.provenance.physics_left->restarts, 0);
  EXPECT_GT(LargestMoveInAFreshWorld_m(held_by_history), 0.01);
  // a scene a restart leaves in place is the scene as settled (the restart's drop not taken)
  EXPECT_EQ(scene::ToJson(GenerateAuthors(5, 8, AuthorsConfig())).dump(), scene::ToJson(GenerateAuthors(5, 8, no_restart)).dump());
  // the count round-trips through the file
  EXPECT_EQ(scene::FromJson(scene::ToJson(s), "s.json").provenance.physics_left->restarts,
            s.provenance.physics_left->restarts);
}

TEST(AuthorsScene, ABadCountIsRefused) {
  EXPECT_THROW(GenerateAuthors(17, 0, AuthorsConfig()), Error);
  EXPECT_THROW(scene::Generate("authors", 4, 0, AuthorsConfig()), Error);  // needs physics
}

}  // namespace
}  // namespace pushtamp::sim
