// golden images of the overview (view.png) and the binary observations (objects.png, bin.png)
// of one fixed scene. regenerate after an intended change with
//   PUSHTAMP_UPDATE_GOLDENS=1 ./build-render/tests/render/test_render --gtest_filter='Golden*'
// then look at the new pngs in tests/render/golden/ before committing them.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "engine/perception/images.h"
#include "engine/perception/observer.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/scene_json.h"
#include "tests/render/gl_fixture.h"
#include "tests/support/test_support.h"

namespace pushtamp::render {
namespace {

namespace fs = std::filesystem;

fs::path GoldenDir() { return fs::path(PUSHTAMP_TEST_DATA_DIR) / "golden"; }

bool UpdateGoldens() {
  const char* env = std::getenv("PUSHTAMP_UPDATE_GOLDENS");
  return env && std::string(env) == "1";
}

// where a failing run leaves its actual images for a look
fs::path ActualDir() {
  const fs::path dir = ::pushtamp::testing_support::TestTempDir() / "pushtamp_golden_actual";
  fs::create_directories(dir);
  return dir;
}

scene::Scene GoldenScene() {
  const fs::path path = GoldenDir() / "scene.json";
  if (!fs::exists(path) && UpdateGoldens()) {
    scene::SaveScene(scene::GenerateInterlock(6, 42, scene::DefaultGeneratorConfig()), path);
  }
  return scene::LoadScene(path);
}

class Golden : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    testing::SharedContext();
    perception::ObservationConfig config = perception::DefaultObservationConfig();
    // modest sizes keep llvmpipe quick
    config.view_camera = config.view_camera.Resized(320, 240);
    observer_ = new perception::Observer(config);
    robot_ = new robot::RobotModel(robot::RobotModel::LoadDefault());
  }
  static void TearDownTestSuite() {
    delete observer_;
    delete robot_;
  }
  static perception::Observer* observer_;
  static robot::RobotModel* robot_;
};
perception::Observer* Golden::observer_ = nullptr;
robot::RobotModel* Golden::robot_ = nullptr;

// binary images: at most max_l2 apart (max_l2^2 differing cells)
void CompareBinary(const cv::Mat& actual, const std::string& name, double max_l2) {
  const fs::path golden = GoldenDir() / name;
  if (UpdateGoldens()) {
    perception::SaveBinaryPng(golden, actual);
    GTEST_SKIP() << "wrote " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " missing; run with PUSHTAMP_UPDATE_GOLDENS=1";
  const cv::Mat expected = perception::LoadBinaryPng(golden);
  const double l2 = perception::ImageDifferenceL2(actual, expected);
  if (l2 > max_l2) perception::SaveBinaryPng(ActualDir() / name, actual);
  EXPECT_LE(l2, max_l2) << name << " differs from its golden; actual image in " << ActualDir();
}

TEST_F(Golden, ObjectsAndBinImages) {
  const scene::Scene scene = GoldenScene();
  const perception::Observation obs = observer_->Observe(scene);
  EXPECT_GT(cv::countNonZero(obs.objects), 500);
  CompareBinary(obs.objects, "objects.png", 2.0);
  CompareBinary(obs.bin, "bin.png", 2.0);
}

TEST_F(Golden, OverviewWithRobot) {
  const scene::Scene scene = GoldenScene();
  const Eigen::VectorXd q_arm = Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7);
  const Eigen::VectorXd q = robot_->FullPositions(q_arm, scene.robot.finger_m);
  const Frame frame = observer_->View(scene, &robot_->tree, q);
  const cv::Mat actual = perception::RgbImage(frame);
  const fs::path golden = GoldenDir() / "view.png";
  if (UpdateGoldens()) {
    perception::SaveRgbPng(golden, actual);
    GTEST_SKIP() << "wrote " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " missing; run with PUSHTAMP_UPDATE_GOLDENS=1";
  const cv::Mat expected = perception::LoadRgbPng(golden);
  ASSERT_EQ(expected.size(), actual.size());
  // tolerance: drivers differ in rounding and edge coverage, not in what is where
  cv::Mat diff;
  cv::absdiff(actual, expected, diff);
  cv::Mat per_pixel;
  cv::transform(diff, per_pixel, cv::Matx13f(1, 1, 1));  // sum of channel differences
  const double mean = cv::mean(diff)[0] / 3.0 + cv::mean(diff)[1] / 3.0 + cv::mean(diff)[2] / 3.0;
  const int bad = cv::countNonZero(per_pixel > 3 * 24);
  const double bad_fraction = static_cast<double>(bad) / actual.total();
  if (mean > 1.5 || bad_fraction > 0.005) perception::SaveRgbPng(ActualDir() / "view.png", actual);
  EXPECT_LE(mean, 1.5) << "actual image in " << ActualDir();
  EXPECT_LE(bad_fraction, 0.005) << bad << " pixels differ by more than 24 a channel; actual in " << ActualDir();
}

}  // namespace
}  // namespace pushtamp::render
