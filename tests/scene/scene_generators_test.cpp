#include "engine/scene/scene_generators.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/common/rotation.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::scene {
namespace {

const GeneratorConfig& Config() {
  static const GeneratorConfig c = DefaultGeneratorConfig();
  return c;
}

void ExpectNoOverlaps(const Scene& s) {
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    for (size_t j = i + 1; j < s.blocks.size(); ++j) {
      EXPECT_FALSE(FootprintsOverlap(s.blocks[i], s.blocks[j], 0.0)) << s.blocks[i].name << " / " << s.blocks[j].name;
    }
  }
}

TEST(Generators, SameSeedSameSceneOtherSeedOtherScene) {
  for (const std::string g : {"uniform", "interlock", "cluster"}) {
    const std::string a = ToJson(Generate(g, 6, 42, Config())).dump();
    EXPECT_EQ(a, ToJson(Generate(g, 6, 42, Config())).dump()) << g;
    EXPECT_NE(a, ToJson(Generate(g, 6, 43, Config())).dump()) << g;
  }
}

TEST(Generators, UniformBlocksAreApartInsideTheCentreRegionOnTheFloor) {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    for (int n : {4, 8}) {
      const Scene s = GenerateUniform(n, seed, Config());
      ASSERT_EQ(static_cast<int>(s.blocks.size()), n);
      ExpectNoOverlaps(s);
      for (const Box& b : s.blocks) {
        EXPECT_DOUBLE_EQ(b.p_WB.z(), 0.025);
        for (const Eigen::Vector2d& c : FootprintCorners(b)) {
          EXPECT_LE(std::abs(c.x() - 0.50), 0.09 + 1e-12);
          EXPECT_LE(std::abs(c.y() - 0.00), 0.13 + 1e-12);
        }
      }
      EXPECT_NO_THROW(Validate(s, "generated"));
    }
  }
}

TEST(Generators, InterlockIsATwoByTwoLatticeWithCentimetreGaps) {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const Scene s = GenerateInterlock(7, seed, Config());
    ASSERT_EQ(s.blocks.size(), 7u);
    ExpectNoOverlaps(s);
    const double yaw = YawOf(s.blocks[0].q_WB.toRotationMatrix());
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (int i = 0; i < 4; ++i) {
      centre += s.blocks[i].p_WB.head<2>() / 4.0;
      EXPECT_NEAR(YawOf(s.blocks[i].q_WB.toRotationMatrix()), yaw, 1e-12);
      // lattice neighbours 0.06 apart, diagonals 0.06 * sqrt(2)
      EXPECT_NEAR((s.blocks[i].p_WB - s.blocks[(i + 1) % 4].p_WB).norm(), 0.06, 1e-12);
      EXPECT_NEAR((s.blocks[i].p_WB - s.blocks[(i + 2) % 4].p_WB).norm(), 0.06 * std::sqrt(2.0), 1e-12);
      // a 1 cm gap: the neighbours' footprints touch when grown by 1 cm but not by 9 mm
      EXPECT_TRUE(FootprintsOverlap(s.blocks[i], s.blocks[(i + 1) % 4], 0.0101));
      EXPECT_FALSE(FootprintsOverlap(s.blocks[i], s.blocks[(i + 1) % 4], 0.0099));
    }
    EXPECT_LE(std::abs(centre.x() - 0.50), 0.01 + 1e-12);
    EXPECT_LE(std::abs(centre.y() - 0.00), 0.01 + 1e-12);
    // the others keep clear of the lattice
    for (size_t k = 4; k < s.blocks.size(); ++k) {
      for (int i = 0; i < 4; ++i) EXPECT_FALSE(FootprintsOverlap(s.blocks[k], s.blocks[i], 0.0099));
    }
  }
}

TEST(Generators, ClusterCubesSitSideBySideOnOneLatticeWithMillimetreGaps) {
  const GeneratorConfig& c = Config();
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const Scene s = Generate("cluster", 6, seed, c);
    ASSERT_EQ(s.blocks.size(), 6u);
    EXPECT_EQ(s.provenance.generator, "cluster");
    ExpectNoOverlaps(s);
    // connected: every cube has a neighbour within the widest gap (grown by the yaw jitter's corners)
    const double reach_m = c.cluster.gap_max_m + c.block_edge_m * c.cluster.yaw_jitter_rad + 1e-9;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    std::vector<int> seen{0}, todo{0};
    while (!todo.empty()) {
      const int i = todo.back();
      todo.pop_back();
      for (int j = 0; j < 6; ++j) {
        if (std::find(seen.begin(), seen.end(), j) == seen.end() && FootprintsOverlap(s.blocks[i], s.blocks[j], reach_m)) {
          seen.push_back(j);
          todo.push_back(j);
        }
      }
    }
    EXPECT_EQ(seen.size(), 6u) << "seed " << seed;
    for (const Box& b : s.blocks) {
      centre += b.p_WB.head<2>() / 6.0;
      EXPECT_DOUBLE_EQ(b.p_WB.z(), c.block_edge_m / 2.0);
    }
    EXPECT_LE((centre - c.bin.center_xy_m).cwiseAbs().maxCoeff(), c.cluster.centre_jitter_m + 1e-12) << seed;
  }
  EXPECT_EQ(ToJson(Generate("cluster", 5, 3, c)).dump(), ToJson(GenerateCluster(5, 3, c)).dump());
  EXPECT_NE(ToJson(GenerateCluster(5, 3, c)).dump(), ToJson(GenerateCluster(5, 4, c)).dump());
}

TEST(Generators, BadArgumentsAreClearErrors) {
  EXPECT_THROW(GenerateCluster(0, 0, Config()), Error);
  EXPECT_THROW(GenerateInterlock(3, 0, Config()), Error);
  EXPECT_THROW(GenerateUniform(40, 0, Config()), Error);
  try {
    Generate("spiral", 5, 0, Config());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("spiral"), std::string::npos);
  }
}

TEST(Generators, FootprintOverlapOfRotatedSquares) {
  Box a, b;
  a.size_m = b.size_m = Eigen::Vector3d::Constant(0.05);
  a.set_X_WB(PoseFromXyzYaw({0, 0, 0}, 0));
  // 45-degree square: its corner reaches 0.0354 from its centre
  b.set_X_WB(PoseFromXyzYaw({0.061, 0, 0}, M_PI / 4));
  EXPECT_FALSE(FootprintsOverlap(a, b, 0.0));
  b.set_X_WB(PoseFromXyzYaw({0.059, 0, 0}, M_PI / 4));
  EXPECT_TRUE(FootprintsOverlap(a, b, 0.0));
}

// the overlap's depth: the shortest move along an edge normal that parts the footprints
TEST(Generators, FootprintPenetrationIsTheDepthOfTheOverlap) {
  Box a, b;
  a.size_m = b.size_m = Eigen::Vector3d::Constant(0.05);
  a.set_X_WB(PoseFromXyzYaw({0, 0, 0}, 0));
  b.set_X_WB(PoseFromXyzYaw({0.049, 0.01, 0}, 0));
  EXPECT_NEAR(FootprintPenetration_m(a, b), 0.001, 1e-12);
  EXPECT_DOUBLE_EQ(FootprintGap_m(a, b), 0.0);
  b.set_X_WB(PoseFromXyzYaw({0.052, 0.0, 0}, 0));
  EXPECT_DOUBLE_EQ(FootprintPenetration_m(a, b), 0.0);
  EXPECT_NEAR(FootprintGap_m(a, b), 0.002, 1e-12);
  // the 45-degree square's corner 1.4 mm into a's face
  b.set_X_WB(PoseFromXyzYaw({0.025 + 0.025 * std::sqrt(2.0) - 0.0014, 0, 0}, M_PI / 4));
  EXPECT_NEAR(FootprintPenetration_m(a, b), 0.0014, 1e-9);
}

}  // namespace
}  // namespace pushtamp::scene
