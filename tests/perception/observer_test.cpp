// the observation pipeline end to end: render (egl, headless) -> depth -> binary images
#include "engine/perception/observer.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/common/error.h"
#include "engine/common/assets.h"
#include "engine/perception/images.h"
#include "engine/scene/scene_generators.h"
#include "tests/render/gl_fixture.h"
#include "tests/support/test_support.h"

namespace pushtamp::perception {
namespace {

// footprint of a box inside the bin interior, by sampling (exact enough at 0.1 mm)
double FootprintInsideInterior(const scene::Box& box, const GridSpec& interior) {
  const Eigen::Isometry3d X_BW = box.X_WB().inverse();
  const double step = 1e-4;
  double area = 0.0;
  for (double x = interior.min_xy_m.x() + 0.5 * step; x < interior.max_xy_m.x(); x += step) {
    for (double y = interior.min_xy_m.y() + 0.5 * step; y < interior.max_xy_m.y(); y += step) {
      const Eigen::Vector3d p_B = X_BW * Eigen::Vector3d(x, y, box.p_WB.z());
      if (std::abs(p_B.x()) <= 0.5 * box.size_m.x() && std::abs(p_B.y()) <= 0.5 * box.size_m.y()) area += step * step;
    }
  }
  return area;
}

ObservationConfig ConfigWith(Sampling sampling) {
  ObservationConfig config = DefaultObservationConfig();
  config.sampling = sampling;
  return config;
}

// every check runs for both ways of making the images: grid cameras and the depth camera
class ObserverTest : public ::testing::TestWithParam<Sampling> {
 protected:
  static void SetUpTestSuite() {
    render::testing::SharedContext();
    grid_ = new Observer(ConfigWith(Sampling::kGridCameras));
    depth_ = new Observer(ConfigWith(Sampling::kDepthCamera));
  }
  static void TearDownTestSuite() {
    delete grid_;
    delete depth_;
  }
  static Observer& observer() { return GetParam() == Sampling::kGridCameras ? *grid_ : *depth_; }
  static Observer *grid_, *depth_;
};
Observer* ObserverTest::grid_ = nullptr;
Observer* ObserverTest::depth_ = nullptr;

TEST_P(ObserverTest, DefaultConfigIsThePaperCamera) {
  const ObservationConfig c = DefaultObservationConfig();
  EXPECT_EQ(c.sampling, Sampling::kGridCameras);
  EXPECT_EQ(c.camera.width_px, 640);
  EXPECT_EQ(c.camera.height_px, 480);
  EXPECT_NEAR(c.camera.FovYRad() * 180.0 / 3.14159265358979, 65.0, 1e-9);
  EXPECT_EQ(c.camera.near_m, 0.1);
  EXPECT_EQ(c.camera.far_m, 1.0);
  EXPECT_EQ(c.rows, 100);
  EXPECT_EQ(c.cols, 100);
}

TEST_P(ObserverTest, ObjectPixelsMatchTheCubesFootprintWithin3Percent) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const scene::Scene scene = scene::GenerateUniform(6, seed, scene::DefaultGeneratorConfig());
    const Observation obs = observer().Observe(scene);
    ASSERT_EQ(obs.objects.rows, 100);
    ASSERT_EQ(obs.objects.cols, 100);
    double area = 0.0;
    for (const scene::Box& b : scene.blocks) area += FootprintInsideInterior(b, obs.object_grid);
    const double analytic = area / obs.object_grid.cell_area_m2();
    EXPECT_NEAR(cv::countNonZero(obs.objects), analytic, 0.03 * analytic) << "seed " << seed;
  }
}

TEST_P(ObserverTest, MovingOneCube2cmChangesTheObjectImageButNotTheBinImage) {
  scene::Scene scene = scene::GenerateUniform(5, 7, scene::DefaultGeneratorConfig());
  const Observation before = observer().Observe(scene);
  const Observation again = observer().Observe(scene);
  // no motion: exactly zero
  EXPECT_EQ(ImageDifferenceL2(before.objects, again.objects), 0.0);
  EXPECT_EQ(ImageDifferenceL2(before.bin, again.bin), 0.0);
  for (const Eigen::Vector3d& shift : {Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0, -0.02, 0)}) {
    scene::Scene moved = scene;
    moved.blocks[2].p_WB += shift;
    const Observation after = observer().Observe(moved);
    const double eps = observer().config().epsilon;
    EXPECT_GT(ImageDifferenceL2(before.objects, after.objects), eps);
    EXPECT_TRUE(ImagesDiffer(before.objects, after.objects, eps));
    EXPECT_FALSE(ImagesDiffer(before.bin, after.bin, eps));
  }
}

TEST_P(ObserverTest, AMovedWallChangesTheBinImage) {
  scene::Scene scene = scene::GenerateUniform(4, 9, scene::DefaultGeneratorConfig());
  const Observation before = observer().Observe(scene);
  // the wall tops, seen from above, cover the walls' footprint
  double wall_area = 0.0;
  for (const scene::Box& w : scene.walls) wall_area += w.size_m.x() * w.size_m.y();
  const double walls_cells = wall_area / before.bin_grid.cell_area_m2();
  // corners overlap if walls share them; allow that and edge cells
  EXPECT_NEAR(cv::countNonZero(before.bin), walls_cells, 0.12 * walls_cells);
  // a wall pushed 1 cm outward
  scene.walls[1].p_WB.x() += 0.01;
  const Observation after = observer().Observe(scene);
  EXPECT_TRUE(ImagesDiffer(before.bin, after.bin, observer().config().epsilon));
  EXPECT_FALSE(ImagesDiffer(before.objects, after.objects, observer().config().epsilon));
}

TEST_P(ObserverTest, BodyIdsNameWhatEachPixelShows) {
  const scene::Scene scene = scene::GenerateUniform(5, 4, scene::DefaultGeneratorConfig());
  const Observation obs = observer().Observe(scene);
  const render::Frame camera_frame = observer().CameraFrame(scene);
  const render::Camera& cam = observer().config().camera;
  ASSERT_EQ(camera_frame.width_px, cam.width_px);
  // project each block centre top into the observation's frame and the depth camera's: that
  // pixel shows the block
  for (size_t i = 0; i < scene.blocks.size(); ++i) {
    const Eigen::Vector3d top = scene.blocks[i].p_WB + Eigen::Vector3d(0, 0, 0.025);
    for (const auto& [frame, camera] : {std::pair{&obs.frame, &obs.object_camera}, std::pair{&camera_frame, &cam}}) {
      const Eigen::Vector2d uv = camera->Project(camera->X_WC.inverse() * top);
      const auto id = frame->body_id[static_cast<size_t>(std::lround(uv.y())) * camera->width_px + std::lround(uv.x())];
      EXPECT_EQ(obs.bodies.body_names.at(id), scene.blocks[i].name);
    }
  }
}

TEST_P(ObserverTest, ConfigErrorsNameTheField) {
  const auto dir = ::pushtamp::testing_support::TestTempDir() / "pushtamp_observer_test";
  std::filesystem::create_directories(dir);
  nlohmann::json j = nlohmann::json::parse(ReadTextFile(AssetPath("config/camera.json")));
  j["observation"]["size_px"] = {100, 0};
  WriteTextFileAtomic(dir / "bad.json", j.dump());
  try {
    LoadObservationConfig(dir / "bad.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("observation.size_px"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
  j = nlohmann::json::parse(ReadTextFile(AssetPath("config/camera.json")));
  j["observation"]["sampling"] = "fisheye";
  WriteTextFileAtomic(dir / "bad.json", j.dump());
  EXPECT_THROW(LoadObservationConfig(dir / "bad.json"), Error);
}

// both samplings read the same footprints: they differ only in cells on an outline (an edge
// cell whose centre lies within a fraction of a camera pixel of a cube or wall edge)
TEST(ObserverSamplings, GridCamerasAndTheDepthCameraDifferOnlyOnOutlines) {
  render::testing::SharedContext();
  Observer grid(ConfigWith(Sampling::kGridCameras)), depth(ConfigWith(Sampling::kDepthCamera));
  auto outline = [](const cv::Mat& image) {
    cv::Mat grown, shrunk;
    cv::dilate(image, grown, cv::Mat());
    cv::erode(image, shrunk, cv::Mat());
    return grown - shrunk;
  };
  for (unsigned seed : {1u, 2u, 3u}) {
    const scene::Scene scene = scene::GenerateInterlock(8, seed, scene::DefaultGeneratorConfig());
    const Observation a = grid.Observe(scene), b = depth.Observe(scene);
    EXPECT_GT(cv::countNonZero(a.objects), 500);
    for (const auto& [x, y] : {std::pair{&a.objects, &b.objects}, std::pair{&a.bin, &b.bin}}) {
      const cv::Mat differ = *x != *y;
      EXPECT_EQ(cv::countNonZero(differ & (outline(*x) == 0)), 0) << "seed " << seed;
      EXPECT_LE(cv::countNonZero(differ), 0.1 * cv::countNonZero(*x)) << "seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Samplings, ObserverTest, ::testing::Values(Sampling::kGridCameras, Sampling::kDepthCamera),
                         [](const ::testing::TestParamInfo<Sampling>& info) {
                           return info.param == Sampling::kGridCameras ? "GridCameras" : "DepthCamera";
                         });

}  // namespace
}  // namespace pushtamp::perception
