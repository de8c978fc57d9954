// cube poses from rendered depth with the sensor noise model: every cube found, no extra,
// errors within the bounds; touching cubes (one blob) are split; a cube resting on
// another is found at its height and the one under it fitted though partly hidden
#include "engine/perception/cube_estimator.h"

#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/perception/images.h"
#include "engine/perception/observer.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/authors_scene.h"
#include "tests/render/gl_fixture.h"
#include "tests/support/test_support.h"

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
  static SceneEstimate EstimateWith(const scene::Scene& truth, std::uint64_t noise_seed, const CubeEstimatorConfig& config) {
    const cv::Mat clean = DepthImage(observer_->CameraFrame(truth));
    const cv::Mat depth = DepthToMillimetres(AddDepthNoise(clean, DefaultDepthNoiseConfig(), noise_seed));
    return EstimateScene(depth, observer_->config().camera, truth, truth.blocks.front(),
                         DepthObservationOptionsOf(observer_->config()), config);
  }
  // every cube found once, none extra, each within the worst-case bounds (matched in
  // height too: a cube found at the wrong level is missed and extra)
  static void ExpectEveryCube(const scene::Scene& truth, const SceneEstimate& e, const std::string& what) {
    const CubeEstimatorConfig config = DefaultCubeEstimatorConfig();
    const CubeMatching m = MatchCubes(truth.blocks, e.cubes.cubes, 0.025, &config);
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

// flat scenes: the levels above the floor find nothing and change nothing (the same cubes, to the
// bit, as the estimator with the floor's level only, which is the estimator before stacked cubes)
TEST_F(CubeEstimatorTest, LevelsAboveTheFloorChangeNothingOnFlatScenes) {
  CubeEstimatorConfig floor_only = DefaultCubeEstimatorConfig();
  floor_only.max_levels = 1;
  const CubeEstimatorConfig levels = DefaultCubeEstimatorConfig();
  ASSERT_GE(levels.max_levels, 2);
  const scene::Scene scenes[] = {scene::GenerateInterlock(6, 2, scene::DefaultGeneratorConfig()), TouchingScene(),
                                 scene::GenerateUniform(8, 11, scene::DefaultGeneratorConfig()),
                                 sim::GenerateAuthors(5, 0, scene::DefaultGeneratorConfig())};
  for (const scene::Scene& truth : scenes) {
    const SceneEstimate a = EstimateWith(truth, 5, floor_only), b = EstimateWith(truth, 5, levels);
    ASSERT_EQ(a.cubes.cubes.size(), b.cubes.cubes.size()) << truth.provenance.generator;
    EXPECT_EQ(a.cubes.blobs, b.cubes.blobs);
    for (size_t i = 0; i < a.cubes.cubes.size(); ++i) {
      EXPECT_EQ(a.cubes.cubes[i].p_WB_xy_m, b.cubes.cubes[i].p_WB_xy_m) << truth.provenance.generator << " " << i;
      EXPECT_EQ(a.cubes.cubes[i].yaw_rad, b.cubes.cubes[i].yaw_rad);
      EXPECT_EQ(b.cubes.cubes[i].level, 1);
      EXPECT_FALSE(b.cubes.cubes[i].hidden);
    }
    EXPECT_EQ(cv::countNonZero(a.cubes.top_mask != b.cubes.top_mask), 0);
  }
}

// a pinned authors' scene with one cube resting flat on another (what physics left, checked)
struct StackedPair {
  int cubes;
  std::uint64_t seed;
  std::string top, under;
};
scene::Scene PinnedStack(const StackedPair& p) {
  const scene::Scene s = sim::GenerateAuthors(p.cubes, p.seed, scene::DefaultGeneratorConfig());
  const auto& resting = s.provenance.physics_left->resting_on;
  EXPECT_NE(std::find(resting.begin(), resting.end(), std::make_pair(p.top, p.under)), resting.end())
      << "authors " << p.cubes << " seed " << p.seed << ": " << p.top << " no longer rests on " << p.under;
  EXPECT_NEAR(s.FindBlock(p.top)->p_WB.z(), 0.075, 0.002);
  return s;
}

// a cube resting on another: both are found, the top one at level 2 (its centre one edge up), the
// one under it though the top one hides part of its top; positions and yaws within the bounds of
// the flat scenes above. 6 cubes seed 2: block_5 rests on block_2 18 mm off its centre, block_2 is
// seen by a corner and the strip beside it
TEST_F(CubeEstimatorTest, FindsACubeRestingOnAnotherAndTheOneUnderIt) {
  const CubeEstimatorConfig config = DefaultCubeEstimatorConfig();
  const scene::Scene truth = PinnedStack({6, 2, "block_5", "block_2"});
  for (std::uint64_t noise_seed : {7u, 8u, 9u}) {
    const SceneEstimate e = Estimate(truth, noise_seed);
    const std::string what = "authors 6 seed 2, noise " + std::to_string(noise_seed);
    ExpectEveryCube(truth, e, what);
    const CubeMatching m = MatchCubes(truth.blocks, e.cubes.cubes, 0.025, &config);
    for (const CubeMatch& c : m.matches) {
      const scene::Box& t = truth.blocks[static_cast<size_t>(c.truth)];
      const CubePose& p = e.cubes.cubes[static_cast<size_t>(c.estimate)];
      EXPECT_EQ(p.level, t.name == "block_5" ? 2 : 1) << what << " " << t.name;
      EXPECT_FALSE(p.hidden) << what << " " << t.name;
      // the height: the level's middle against the true centre, within 3 mm
      EXPECT_NEAR(CubeCentre(p, config).z(), t.p_WB.z(), 0.003) << what << " " << t.name;
    }
    // the solver's scene stands the top cube's estimate on the other's
    ASSERT_EQ(e.scene.blocks.size(), truth.blocks.size());
    int stacked = 0;
    for (const scene::Box& b : e.scene.blocks) stacked += std::abs(b.p_WB.z() - 0.075) < 1e-9 ? 1 : 0;
    EXPECT_EQ(stacked, 1) << what;
    // the lower cube is partly hidden: its level's mask counts the hidden cells
    ASSERT_EQ(e.cubes.hidden_masks.size(), static_cast<size_t>(config.max_levels));
    ASSERT_FALSE(e.cubes.hidden_masks[0].empty());
    EXPECT_GT(cv::countNonZero(e.cubes.hidden_masks[0]), 1000) << what;
  }
}

// 4 cubes seed 7 (pinned in tests/sim/authors_scene_test.cpp): block_2 rests on block_0 4 mm off
// its centre and turned 0.72 rad from it, so the camera sees a few cells of block_0's corners at
// most: it is put right under block_2 (hidden), where it is, but with block_2's yaw (the camera
// cannot tell it), and the top one at level 2
TEST_F(CubeEstimatorTest, ACubeSeenOnlyByACornerOrTwoIsPutUnderTheOneOnIt) {
  const CubeEstimatorConfig config = DefaultCubeEstimatorConfig();
  const scene::Scene truth = PinnedStack({4, 7, "block_2", "block_0"});
  for (std::uint64_t noise_seed : {7u, 8u, 9u}) {
    const SceneEstimate e = Estimate(truth, noise_seed);
    const std::string what = "authors 4 seed 7, noise " + std::to_string(noise_seed);
    const CubeMatching m = MatchCubes(truth.blocks, e.cubes.cubes, 0.025, &config);
    ASSERT_EQ(m.matches.size(), 4u) << what;
    EXPECT_TRUE(m.extra.empty()) << what;
    for (const CubeMatch& c : m.matches) {
      const scene::Box& t = truth.blocks[static_cast<size_t>(c.truth)];
      const CubePose& p = e.cubes.cubes[static_cast<size_t>(c.estimate)];
      EXPECT_LE(c.position_error_m, 0.006) << what << " " << t.name;
      EXPECT_NEAR(CubeCentre(p, config).z(), t.p_WB.z(), 0.003) << what << " " << t.name;
      EXPECT_EQ(p.hidden, t.name == "block_0") << what << " " << t.name;
      if (t.name != "block_0") {
        EXPECT_LE(c.yaw_error_rad, 6.0 * M_PI / 180.0) << what << " " << t.name;
      }
    }
  }
}

// a cube on another that hides it whole: nothing of the lower one is seen, so it is put right
// under the one seen on it (a cube one edge up stands on something)
TEST_F(CubeEstimatorTest, ACubeWhollyHiddenUnderAnotherIsPutUnderIt) {
  scene::Scene truth = scene::GenerateUniform(3, 5, scene::DefaultGeneratorConfig());
  const double e = truth.blocks[0].size_m.z();
  truth.blocks[1].p_WB = truth.blocks[0].p_WB + Eigen::Vector3d(0, 0, e);
  truth.blocks[1].q_WB = truth.blocks[0].q_WB;
  const SceneEstimate est = Estimate(truth, 4);
  ExpectEveryCube(truth, est, "a cube on another, aligned");
  int hidden = 0;
  for (const CubePose& c : est.cubes.cubes) hidden += c.hidden ? 1 : 0;
  EXPECT_EQ(hidden, 1);
}

TEST(CubeEstimatorConfig, StackedFieldsAreReadAndCheckedNamingTheFile) {
  const CubeEstimatorConfig c = DefaultCubeEstimatorConfig();
  EXPECT_EQ(c.max_levels, 3);
  EXPECT_DOUBLE_EQ(c.occlusion_margin_m, 0.01);
  EXPECT_DOUBLE_EQ(c.min_visible_fraction, 0.02);
  // a file without them (from before stacked cubes) reads the defaults; a bad one is named
  nlohmann::json j = nlohmann::json::parse(std::ifstream(AssetPath("config/depth_noise.json")));
  for (const char* key : {"max_levels", "occlusion_margin_m", "min_visible_fraction"}) j["cube_estimator"].erase(key);
  const auto path = ::pushtamp::testing_support::TestTempDir() / "cube_estimator_levels.json";
  std::ofstream(path) << j.dump();
  EXPECT_EQ(LoadCubeEstimatorConfig(path, 0.05).max_levels, 3);
  j["cube_estimator"]["max_levels"] = 0;
  std::ofstream(path) << j.dump();
  const std::string error = ::pushtamp::testing_support::ErrorOf([&] { LoadCubeEstimatorConfig(path, 0.05); });
  EXPECT_NE(error.find("cube_estimator_levels.json"), std::string::npos) << error;
  EXPECT_NE(error.find("max_levels"), std::string::npos) << error;
}

TEST(FoldQuarterTurn, FoldsIntoMinusToPlusQuarterPi) {
  EXPECT_NEAR(FoldQuarterTurn(0.1), 0.1, 1e-12);
  EXPECT_NEAR(FoldQuarterTurn(0.1 + M_PI / 2), 0.1, 1e-12);
  EXPECT_NEAR(FoldQuarterTurn(0.1 - 3 * M_PI / 2), 0.1, 1e-12);
  EXPECT_NEAR(FoldQuarterTurn(M_PI / 4 + 0.01), -M_PI / 4 + 0.01, 1e-12);
}

TEST(MatchCubes, WithHeightsACubeAtAnotherLevelIsNoMatch) {
  scene::Box under, top;
  under.p_WB = Eigen::Vector3d(0.5, 0.0, 0.025);
  top.p_WB = Eigen::Vector3d(0.51, 0.0, 0.075);
  CubePose seen_top;
  seen_top.p_WB_xy_m = Eigen::Vector2d(0.504, 0.0);
  seen_top.level = 2;
  const CubeEstimatorConfig config = DefaultCubeEstimatorConfig();
  // in x, y alone the nearer true cube is taken; with heights the one at its level
  EXPECT_EQ(MatchCubes({under, top}, {seen_top}, 0.025).matches[0].truth, 0);
  const CubeMatching m = MatchCubes({under, top}, {seen_top}, 0.025, &config);
  ASSERT_EQ(m.matches.size(), 1u);
  EXPECT_EQ(m.matches[0].truth, 1);
  EXPECT_EQ(m.missed, std::vector<int>{0});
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
