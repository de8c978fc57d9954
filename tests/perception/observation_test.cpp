// the binary top view on synthetic depth images made by a tiny cpu ray caster (no gl)
#include "engine/perception/observation.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/perception/images.h"

namespace pushtamp::perception {
namespace {

struct SynthBox {
  Eigen::Vector3d centre;
  Eigen::Vector3d size;
  double yaw = 0.0;
};

// depth (z in the camera frame) of the first box or the floor z = 0 along each pixel's ray
cv::Mat RayCastDepth(const render::Camera& camera, const std::vector<SynthBox>& boxes) {
  cv::Mat depth(camera.height_px, camera.width_px, CV_32F);
  for (int v = 0; v < camera.height_px; ++v) {
    for (int u = 0; u < camera.width_px; ++u) {
      Eigen::Vector3d o, d;
      camera.PixelRay(u, v, &o, &d);
      double best = d.z() < 0 ? -o.z() / d.z() : std::numeric_limits<double>::infinity();
      for (const SynthBox& b : boxes) {
        // slab test in the box frame
        const Eigen::Matrix3d R = Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Eigen::Vector3d ol = R.transpose() * (o - b.centre), dl = R.transpose() * d;
        double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) {
          const double h = 0.5 * b.size[k];
          if (std::abs(dl[k]) < 1e-15) {
            if (std::abs(ol[k]) > h) t0 = t1 + 1;
            continue;
          }
          double a = (-h - ol[k]) / dl[k], c = (h - ol[k]) / dl[k];
          if (a > c) std::swap(a, c);
          t0 = std::max(t0, a);
          t1 = std::min(t1, c);
        }
        if (t0 <= t1 && t0 < best) best = t0;
      }
      const Eigen::Vector3d p_C = camera.X_WC.inverse() * (o + best * d);
      depth.at<float>(v, u) = std::isfinite(best) ? static_cast<float>(p_C.z()) : 0.0f;
    }
  }
  return depth;
}

render::Camera BinCamera(int w, int h) {
  return render::Camera::Perspective(w, h, 65.0 * std::numbers::pi / 180.0, 0.1, 1.0,
                                     render::LookAt({0.5, 0.0, 0.5}, {0.5, 0.0, 0.0}, {1.0, 0.0, 0.0}));
}

scene::BinSpec Bin() { return scene::BinSpec{}; }

TEST(GridSpec, CellsTileTheBinInteriorAsTheCameraSeesIt) {
  const GridSpec g = BinInteriorGrid(Bin(), 100, 100);
  EXPECT_NEAR(g.cell_dx_m(), 0.0026, 1e-12);
  EXPECT_NEAR(g.cell_dy_m(), 0.0038, 1e-12);
  // row 0 is the far edge (large x), column 0 the left edge (large y)
  EXPECT_GT(g.CellCentre(0, 0).x(), g.CellCentre(99, 0).x());
  EXPECT_GT(g.CellCentre(0, 0).y(), g.CellCentre(0, 99).y());
  int r = -1, c = -1;
  ASSERT_TRUE(g.CellOf(g.CellCentre(17, 83), &r, &c));
  EXPECT_EQ(r, 17);
  EXPECT_EQ(c, 83);
  EXPECT_FALSE(g.CellOf({0.0, 0.0}, &r, &c));
  const GridSpec outer = BinOuterGrid(Bin(), 0.02, 50, 60);
  EXPECT_NEAR(outer.max_xy_m.x() - outer.min_xy_m.x(), 0.26 + 2 * 0.07, 1e-12);
  EXPECT_THROW(BinInteriorGrid(Bin(), 0, 10), Error);
}

TEST(HeightAboveFloor, RecoversFloorAndBoxTops) {
  const render::Camera camera = BinCamera(160, 120);
  const cv::Mat depth = RayCastDepth(camera, {{{0.5, 0.0, 0.025}, {0.05, 0.05, 0.05}}});
  const cv::Mat h = HeightAboveFloor(depth, camera, 0.0);
  EXPECT_NEAR(h.at<float>(60, 80), 0.05, 1e-5);   // centre: the cube top
  EXPECT_NEAR(h.at<float>(5, 5), 0.0, 1e-5);      // corner: the floor
  cv::Mat none = depth.clone();
  none.at<float>(0, 0) = 0.0f;
  EXPECT_TRUE(std::isnan(HeightAboveFloor(none, camera, 0.0).at<float>(0, 0)));
}

// 1 where a cell centre lies in some box's footprint: what the top view promises to sample
cv::Mat TruthAtCellCentres(const GridSpec& grid, const std::vector<SynthBox>& boxes) {
  cv::Mat truth = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      const Eigen::Vector2d xy = grid.CellCentre(r, c);
      for (const SynthBox& b : boxes) {
        const Eigen::Vector2d l = Eigen::Rotation2Dd(-b.yaw) * (xy - b.centre.head<2>());
        if (std::abs(l.x()) <= 0.5 * b.size.x() && std::abs(l.y()) <= 0.5 * b.size.y()) {
          truth.at<std::uint8_t>(r, c) = 1;
        }
      }
    }
  }
  return truth;
}

TEST(BinaryTopView, SamplesFootprintsDespitePerspectiveAndSideFaces) {
  const render::Camera camera = BinCamera(640, 480);
  const GridSpec grid = BinInteriorGrid(Bin(), 100, 100);
  // cubes well off the optical axis show big side faces; the top view must not count them
  const std::vector<SynthBox> boxes{{{0.42, 0.14, 0.025}, {0.05, 0.05, 0.05}, 0.4},
                                    {{0.58, -0.12, 0.025}, {0.05, 0.05, 0.05}, -0.2},
                                    {{0.51, 0.01, 0.025}, {0.05, 0.05, 0.05}, 0.7},
                                    {{0.43, -0.09, 0.025}, {0.05, 0.05, 0.05}, 1.1}};
  const cv::Mat depth = RayCastDepth(camera, boxes);
  const cv::Mat image = BinaryTopView(depth, camera, grid);
  // against the cells whose centres are covered: only pixel-sized edge quantisation differs
  const cv::Mat truth = TruthAtCellCentres(grid, boxes);
  const int truth_cells = cv::countNonZero(truth);
  EXPECT_LE(cv::countNonZero(image != truth), 0.03 * truth_cells);
  // against the analytic area (a 5 cm cube is only 19 x 13 cells, so sampling adds its share)
  const double analytic_cells = boxes.size() * 0.05 * 0.05 / grid.cell_area_m2();
  EXPECT_NEAR(cv::countNonZero(image), analytic_cells, 0.03 * analytic_cells);
  // the cell under a cube centre is set, the cell under empty floor is not
  int r, c;
  ASSERT_TRUE(grid.CellOf({0.42, 0.14}, &r, &c));
  EXPECT_EQ(image.at<std::uint8_t>(r, c), 1);
  ASSERT_TRUE(grid.CellOf({0.60, 0.10}, &r, &c));
  EXPECT_EQ(image.at<std::uint8_t>(r, c), 0);
}

TEST(TopDownGridCamera, OnePixelStraightAboveEachCellCentre) {
  for (const GridSpec& grid : {BinInteriorGrid(Bin(), 100, 100), BinOuterGrid(Bin(), 0.02, 50, 70)}) {
    const render::Camera camera = TopDownGridCamera(grid, 1.0, 0.05, 2.0);
    ASSERT_EQ(camera.width_px, grid.cols);
    ASSERT_EQ(camera.height_px, grid.rows);
    const Eigen::Isometry3d X_CW = camera.X_WC.inverse();
    for (const auto& [r, c] : {std::pair{0, 0}, std::pair{grid.rows - 1, 0}, std::pair{7, grid.cols - 1}}) {
      const Eigen::Vector2d xy = grid.CellCentre(r, c);
      // a floor point and one 5 cm above it land on the same pixel centre (u, v) = (c, r)
      for (double z : {0.0, 0.05}) {
        const Eigen::Vector2d uv = camera.Project(X_CW * Eigen::Vector3d(xy.x(), xy.y(), z));
        EXPECT_NEAR(uv.x(), c, 1e-9);
        EXPECT_NEAR(uv.y(), r, 1e-9);
      }
    }
    EXPECT_NEAR((X_CW * Eigen::Vector3d(0.5, 0.0, 0.05)).z(), 0.95, 1e-12);  // depth = eye height - z
  }
  EXPECT_THROW(TopDownGridCamera(BinInteriorGrid(Bin(), 10, 10), 1.0, 0.5, 0.5), Error);
}

TEST(BinaryTopView, GridCameraSamplesEveryCellCentreExactly) {
  const GridSpec grid = BinInteriorGrid(Bin(), 100, 100);
  const render::Camera camera = TopDownGridCamera(grid, 1.0, 0.05, 2.0);
  const std::vector<SynthBox> boxes{{{0.42, 0.14, 0.025}, {0.05, 0.05, 0.05}, 0.4},
                                    {{0.58, -0.12, 0.025}, {0.05, 0.05, 0.05}, -0.2},
                                    {{0.51, 0.01, 0.025}, {0.05, 0.05, 0.05}, 0.7}};
  const cv::Mat image = BinaryTopView(RayCastDepth(camera, boxes), camera, grid);
  EXPECT_EQ(cv::countNonZero(image != TruthAtCellCentres(grid, boxes)), 0);
  // a 5 mm slab stays below the 1 cm threshold here too
  EXPECT_EQ(cv::countNonZero(BinaryTopView(RayCastDepth(camera, {{{0.5, 0.0, 0.0025}, {0.1, 0.1, 0.005}}}), camera, grid)), 0);
}

TEST(BinaryTopView, CoarseCameraStillFindsTheCubes) {
  const render::Camera camera = BinCamera(100, 100);
  const GridSpec grid = BinInteriorGrid(Bin(), 100, 100);
  const std::vector<SynthBox> boxes{{{0.45, 0.05, 0.025}, {0.05, 0.05, 0.05}, 0.3}};
  const cv::Mat image = BinaryTopView(RayCastDepth(camera, boxes), camera, grid);
  const double analytic_cells = 0.05 * 0.05 / grid.cell_area_m2();
  // 6 mm pixels against 2.6 x 3.8 mm cells: edges are a pixel coarse
  EXPECT_NEAR(cv::countNonZero(image), analytic_cells, 0.15 * analytic_cells);
}

TEST(BinaryTopView, LowThingsAndMaskedPixelsDoNotCount) {
  const render::Camera camera = BinCamera(320, 240);
  const GridSpec grid = BinInteriorGrid(Bin(), 60, 60);
  // a 5 mm slab is below the 1 cm threshold
  const cv::Mat flat = RayCastDepth(camera, {{{0.5, 0.0, 0.0025}, {0.1, 0.1, 0.005}}});
  EXPECT_EQ(cv::countNonZero(BinaryTopView(flat, camera, grid)), 0);
  const cv::Mat cube = RayCastDepth(camera, {{{0.5, 0.0, 0.025}, {0.05, 0.05, 0.05}}});
  EXPECT_GT(cv::countNonZero(BinaryTopView(cube, camera, grid)), 0);
  const cv::Mat nothing = cv::Mat::zeros(cube.size(), CV_8U);
  EXPECT_EQ(cv::countNonZero(BinaryTopView(cube, camera, grid, {}, nothing)), 0);
  EXPECT_THROW(BinaryTopView(cube, camera, grid, {}, cv::Mat::zeros(3, 3, CV_8U)), Error);
  EXPECT_THROW(BinaryTopView(cube, BinCamera(10, 10), grid), Error);
}

TEST(BinaryTopView, MovingACube2cmExceedsEpsilonAndNoMotionIsExactlyZero) {
  const render::Camera camera = BinCamera(320, 240);
  const GridSpec grid = BinInteriorGrid(Bin(), 100, 100);
  const SynthBox a{{0.5, 0.0, 0.025}, {0.05, 0.05, 0.05}, 0.1};
  SynthBox b = a;
  b.centre.y() += 0.02;
  const cv::Mat before = BinaryTopView(RayCastDepth(camera, {a}), camera, grid);
  const cv::Mat same = BinaryTopView(RayCastDepth(camera, {a}), camera, grid);
  const cv::Mat after = BinaryTopView(RayCastDepth(camera, {b}), camera, grid);
  EXPECT_EQ(ImageDifferenceL2(before, same), 0.0);
  EXPECT_GT(ImageDifferenceL2(before, after), 3.0);
}

}  // namespace
}  // namespace pushtamp::perception
