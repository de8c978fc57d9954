// cube poses from rendered depth with the sensor noise model: every cube found, no extra,
// errors within the bounds; touching cubes (one blob) are split
#include "engine/perception/cube_estimator.h"

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/perception/images.h"
#include "engine/perception/observer.h"
#include "engine/scene/scene_generators.h"
#include "tests/render/gl_fixture.h"

namespace pushtamp::perception {
namespace {

class CubeEstimatorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    render::testing::SharedContext();
    observer_ = new Observer(DefaultObservationConfig());
  }
  static void TearDownTestSuite() { delete observer_; }

  // the noisy 16UC1 depth the sensor would send, and what the estimator makes of it
  static SceneEstimate Estimate(const scene::Scene& truth, std::uint64_t noise_seed, bool noise = true) {
    const cv::Mat clean = DepthImage(observer_->CameraFrame(truth));
    const cv::Mat depth = DepthToMillimetres(noise ? AddDepthNoise(clean, DefaultDepthNoiseConfig(), noise_seed) : clean);
    return EstimateScene(depth, observer_->config().camera, truth, truth.blocks.front(),
                         DepthObservationOptionsOf(observer_->config()), DefaultCubeEstimatorConfig());
  }
  // every cube found once, none extra, each within the worst-case bounds
  static void ExpectEveryCube(const scene::Scene& truth, const SceneEstimate& e, const std::string& what) {
    const CubeMatching m = MatchCubes(truth.blocks, e.cubes.cubes, 0.025);
    EXPECT_TRUE(m.missed.empty()) << what << ": " << m.missed.size() << " cube(s) missed";
    EXPECT_TRUE(m.extra.empty()) << what << ": " << m.extra.size() << " extra cube(s)";
    EXPECT_EQ(m.matches.size(), truth.blocks.size()) << what;
    for (const CubeMatch& c : m.matches) {
      EXPECT_LE(c.position_error_m, 0.006) << what << " " << truth.blocks[c.truth].name;
      EXPECT_LE(c.yaw_error_rad, 6.0 * M_PI / 180.0) << what << " " << truth.blocks[c.truth].name;
    }
  }
  static Observer* observer_;
};
Observer* CubeEstimatorTest::observer_ = nullptr;

// two cubes side by side with no gap and a third against both, shifted by a third of an edge
scene::Scene TouchingScene() {
  scene::Scene s = scene::GenerateUniform(3, 5, scene::DefaultGeneratorConfig());
  const double e = s.blocks[0].size_m.x();
  const Eigen::Vector2d c = s.bin.center_xy_m;
  const double yaw = 0.3;
  const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d across(-std::sin(yaw), std::cos(yaw));
  const Eigen::Vector2d centres[3] = {c - 0.5 * e * along, c + 0.5 * e * along, c + 1.0 * e * across + 0.3 * e * along};
  for (int i = 0; i < 3; ++i) {
    s.blocks[i].p_WB = Eigen::Vector3d(centres[i].x(), centres[i].y(), 0.5 * e);
    s.blocks[i].q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  }
  return s;
}

TEST_F(CubeEstimatorTest, FindsEveryCubeOfInterlockScenesFromNoisyDepth) {
  for (int seed = 1; seed <= 3; ++seed) {
    const scene::Scene truth = scene::GenerateInterlock(4 + seed, seed, scene::DefaultGeneratorConfig());
    ExpectEveryCube(truth, Estimate(truth, seed), "interlock seed " + std::to_string(seed));
  }
}

TEST_F(CubeEstimatorTest, FindsEveryCubeOfUniformScenesFromNoisyDepth) {
  for (int seed = 11; seed <= 12; ++seed) {
    const scene::Scene truth = scene::GenerateUniform(8, seed, scene::DefaultGeneratorConfig());
    ExpectEveryCube(truth, Estimate(truth, seed), "uniform seed " + std::to_string(seed));
  }
}

TEST_F(CubeEstimatorTest, SplitsTouchingCubesOutOfOneBlob) {
  const scene::Scene truth = TouchingScene();
  const SceneEstimate e = Estimate(truth, 3);
  ExpectEveryCube(truth, e, "touching");
  EXPECT_EQ(e.cubes.blobs, 1) << "the three cubes touch: one blob";
  for (const CubePose& c : e.cubes.cubes) EXPECT_EQ(c.blob_cubes, 3);
}

TEST_F(CubeEstimatorTest, CleanDepthGivesSubMillimetrePositions) {
  const scene::Scene truth = scene::GenerateInterlock(6, 4, scene::DefaultGeneratorConfig());
  const SceneEstimate e = Estimate(truth, 0, false);
  const CubeMatching m = MatchCubes(truth.blocks, e.cubes.cubes, 0.025);
  ASSERT_EQ(m.matches.size(), truth.blocks.size());
  for (const CubeMatch& c : m.matches) {
    EXPECT_LE(c.position_error_m, 0.0015) << truth.blocks[c.truth].name;
    EXPECT_LE(c.yaw_error_rad, 2.0 * M_PI / 180.0) << truth.blocks[c.truth].name;
  }
}

TEST_F(CubeEstimatorTest, AnEmptyBinHasNoCubes) {
  scene::Scene truth = scene::GenerateUniform(1, 1, scene::DefaultGeneratorConfig());
  const scene::Box block = truth.blocks.front();
  truth.blocks.clear();
  const cv::Mat clean = DepthImage(observer_->CameraFrame(truth));
  const SceneEstimate e = EstimateScene(DepthToMillimetres(AddDepthNoise(clean, DefaultDepthNoiseConfig(), 9)),
                                        observer_->config().camera, truth, block,
                                        DepthObservationOptionsOf(observer_->config()), DefaultCubeEstimatorConfig());
  EXPECT_TRUE(e.cubes.cubes.empty());
  EXPECT_TRUE(e.scene.blocks.empty());
  EXPECT_EQ(cv::countNonZero(e.observation.objects), 0);
}

TEST_F(CubeEstimatorTest, TheEstimatedSceneStandsItsCubesOnTheFloor) {
  const scene::Scene truth = scene::GenerateInterlock(5, 2, scene::DefaultGeneratorConfig());
  const SceneEstimate e = Estimate(truth, 2);
  ASSERT_EQ(e.scene.blocks.size(), truth.blocks.size());
  for (size_t i = 0; i < e.scene.blocks.size(); ++i) {
    EXPECT_EQ(e.scene.blocks[i].name, "block_" + std::to_string(i));
    EXPECT_NEAR(e.scene.blocks[i].p_WB.z(), 0.5 * truth.blocks[0].size_m.z(), 1e-12);
    EXPECT_EQ(e.scene.blocks[i].mass_kg, truth.blocks[0].mass_kg);
  }
  EXPECT_EQ(e.scene.walls.size(), truth.walls.size());
}

TEST(FoldQuarterTurn, FoldsIntoMinusToPlusQuarterPi) {
  EXPECT_NEAR(FoldQuarterTurn(0.1), 0.1, 1e-12);
  EXPECT_NEAR(FoldQuarterTurn(0.1 + M_PI / 2), 0.1, 1e-12);
  EXPECT_NEAR(FoldQuarterTurn(0.1 - 3 * M_PI / 2), 0.1, 1e-12);
  EXPECT_NEAR(FoldQuarterTurn(M_PI / 4 + 0.01), -M_PI / 4 + 0.01, 1e-12);
}

TEST(MatchCubes, CountsMissedAndExtra) {
  scene::Box a, b;
  a.p_WB = Eigen::Vector3d(0.5, 0.0, 0.025);
  b.p_WB = Eigen::Vector3d(0.6, 0.0, 0.025);
  CubePose near_a, far_away;
  near_a.p_WB_xy_m = Eigen::Vector2d(0.502, 0.0);
  far_away.p_WB_xy_m = Eigen::Vector2d(0.3, 0.1);
  const CubeMatching m = MatchCubes({a, b}, {far_away, near_a}, 0.025);
  ASSERT_EQ(m.matches.size(), 1u);
  EXPECT_EQ(m.matches[0].truth, 0);
  EXPECT_EQ(m.matches[0].estimate, 1);
  EXPECT_NEAR(m.matches[0].position_error_m, 0.002, 1e-12);
  EXPECT_EQ(m.missed, std::vector<int>{1});
  EXPECT_EQ(m.extra, std::vector<int>{0});
}

}  // namespace
}  // namespace pushtamp::perception
