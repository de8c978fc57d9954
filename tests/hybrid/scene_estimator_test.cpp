#include "engine/hybrid/scene_estimator.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "engine/hybrid/hybrid_world.h"
#include "engine/scene/scene_generators.h"
#include "tests/pusher/pusher_fixture.h"

namespace pushtamp::hybrid {
namespace {

HybridWorld& EstimatorTestWorld() {
  static HybridWorld world = HybridWorld::Default();
  return world;
}

Eigen::Quaterniond Yaw(double rad) { return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ())); }

// a cube looks the same turned a quarter or rolled onto a side: only what is left over counts
TEST(SceneEstimator, TheNearestCubeFrameLeavesOnlyTheRotationACameraCouldSee) {
  double rad = -1.0;
  const Eigen::Quaterniond turned = Yaw(M_PI / 2 + 0.03);
  const Eigen::Quaterniond near = NearestCubeFrame(turned, Yaw(0.0), &rad);
  EXPECT_NEAR(rad, 0.03, 1e-9);
  EXPECT_NEAR(Eigen::AngleAxisd(near.inverse() * Yaw(0.0)).angle(), 0.03, 1e-9);
  // the same cube: the frame changed by a symmetry only
  EXPECT_NEAR((near.toRotationMatrix() * Eigen::Vector3d::UnitZ()).z(), 1.0, 1e-9);
  const Eigen::Quaterniond rolled = Yaw(0.02) * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  NearestCubeFrame(Yaw(0.0), rolled, &rad);
  EXPECT_NEAR(rad, 0.02, 1e-9);
}

TEST(SceneEstimator, PosesAreComparedCubeByCubeByName) {
  const scene::Scene truth = pusher::testing::Interlock2x2();
  scene::Scene seen = truth;
  seen.blocks[1].p_WB.x() += 0.003;
  seen.blocks[2].q_WB = Yaw(-M_PI / 2 + 0.05);
  PoseErrors e = ComparePoses(truth, seen);
  EXPECT_EQ(e.cubes, 4);
  EXPECT_TRUE(e.complete());
  EXPECT_NEAR(e.max_position_error_m, 0.003, 1e-12);
  EXPECT_NEAR(e.max_rotation_error_rad, 0.05, 1e-9);
  // one cube not seen, one seen that is not there
  seen.blocks.erase(seen.blocks.begin());
  seen.blocks.push_back(truth.blocks[0]);
  seen.blocks.back().name = "unexplained_0";
  e = ComparePoses(truth, seen);
  EXPECT_EQ(e.missed, 1);
  EXPECT_EQ(e.extra, 1);
  EXPECT_FALSE(e.complete());
}

// why an estimate is incomplete, cube by cube, from what the truth shows of each cube it lacks (a
// tilted one, one flat on a cube) and where each cube seen that is not there was seen; no commas
TEST(SceneEstimator, MissesAreDescribedCubeByCube) {
  scene::Scene truth = pusher::testing::Interlock2x2();
  const double e = truth.blocks[0].size_m.z();
  truth.blocks[1].q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
  truth.blocks[1].p_WB.z() = 0.04;
  truth.blocks[2].p_WB.z() = 1.5 * e;
  scene::Scene seen = truth;
  EXPECT_EQ(DescribeMisses(truth, seen), "");
  seen.blocks.erase(seen.blocks.begin() + 1, seen.blocks.begin() + 3);
  seen.blocks.push_back(truth.blocks[0]);
  seen.blocks.back().name = "unexplained_0";
  const std::string why = DescribeMisses(truth, seen);
  EXPECT_NE(why.find(truth.blocks[1].name + " missed: tilted 0.400 rad with its centre 40 mm up (the estimator fits flat tops only)"),
            std::string::npos) << why;
  EXPECT_NE(why.find(truth.blocks[2].name + " missed: flat at level 2 (on a cube) with its top 100 mm up"), std::string::npos) << why;
  EXPECT_NE(why.find("unexplained_0 seen at x "), std::string::npos) << why;
  EXPECT_EQ(why.find(','), std::string::npos) << why;
}

// the estimate from rendered noisy depth: the true cubes' names, off by a measurable amount of
// millimetres, and a new noise draw for each image
TEST(SceneEstimator, TheDepthEstimatorNamesTheTrueCubesAndIsMeasurablyOff) {
  const scene::Scene truth = scene::GenerateUniform(4, 11, scene::DefaultGeneratorConfig());
  DepthEstimator estimator(*EstimatorTestWorld().oracle, 5);
  const scene::Scene first = estimator.Estimate(truth), second = estimator.Estimate(truth);
  EXPECT_EQ(estimator.images(), 2);
  std::set<std::string> names;
  for (const scene::Box& b : truth.blocks) names.insert(b.name);
  ASSERT_EQ(first.blocks.size(), truth.blocks.size());
  for (const scene::Box& b : first.blocks) EXPECT_TRUE(names.count(b.name)) << b.name;
  const PoseErrors e = ComparePoses(truth, first);
  EXPECT_TRUE(e.complete());
  EXPECT_GT(e.max_position_error_m, 1e-5);
  EXPECT_LT(e.max_position_error_m, 0.005);
  EXPECT_LT(e.max_rotation_error_rad, 0.05);
  // the rest of the scene is the truth's
  EXPECT_EQ(first.walls.size(), truth.walls.size());
  EXPECT_EQ(first.plate.p_WB, truth.plate.p_WB);
  // another image, another draw of the noise
  EXPECT_GT(ComparePoses(first, second).max_position_error_m, 0.0);
}

}  // namespace
}  // namespace pushtamp::hybrid
