#include "ui/orbit_camera.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/scene/scene_generators.h"
#include "ui/push_backend.h"
#include "ui/studio.h"

namespace pushtamp::ui {
namespace {

scene::Box Cube(const std::string& name, const Eigen::Vector3d& p, double yaw = 0.0) {
  scene::Box b;
  b.name = name;
  b.size_m = Eigen::Vector3d::Constant(0.05);
  b.p_WB = p;
  b.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return b;
}

TEST(RayBox, HitsFromAboveAndMissesBeside) {
  const scene::Box b = Cube("b", {0.5, 0.0, 0.025}, 0.4);
  const auto t = RayBoxDistance({0.5, 0.0, 1.0}, {0, 0, -1}, b);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 1.0 - 0.05, 1e-9);
  EXPECT_FALSE(RayBoxDistance({0.6, 0.0, 1.0}, {0, 0, -1}, b).has_value());
  // pointing away
  EXPECT_FALSE(RayBoxDistance({0.5, 0.0, 1.0}, {0, 0, 1}, b).has_value());
  // a corner of the rotated footprint: inside the rotated box, outside the axis-aligned one
  const Eigen::Vector2d corner = Eigen::Rotation2Dd(0.4) * Eigen::Vector2d(0.024, 0.024);
  EXPECT_TRUE(RayBoxDistance({0.5 + corner.x(), corner.y(), 1.0}, {0, 0, -1}, b).has_value());
}

TEST(PickBox, NearestBlockWinsOverTheWallBehindIt) {
  scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  s.blocks.push_back(Cube("block_0", {0.50, 0.0, 0.025}));
  s.blocks.push_back(Cube("block_1", {0.50, 0.1, 0.025}));
  const auto hit = PickBox(s, {0.50, 0.1, 1.0}, {0, 0, -1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->body, "block_1");
  EXPECT_NEAR(hit->p_W.z(), 0.05, 1e-9);
  // sideways along +x from inside the bin: block_0 before wall_x_max
  const auto side = PickBox(s, {0.40, 0.0, 0.025}, {1, 0, 0});
  ASSERT_TRUE(side.has_value());
  EXPECT_EQ(side->body, "block_0");
  EXPECT_FALSE(PickBox(s, {3.0, 3.0, 1.0}, {0, 0, 1}).has_value());
}

TEST(OrbitCamera, LooksAtTheTargetAndClampsPitchAndZoom) {
  OrbitCamera c = OrbitCamera::FromDefaults(OrbitDefaults{});
  const render::Camera cam = c.ToCamera(640, 480);
  const Eigen::Vector3d p_C = cam.X_WC.inverse() * c.target_m;
  const Eigen::Vector2d uv = cam.Project(p_C);
  EXPECT_NEAR(uv.x(), cam.cx, 1e-6);
  EXPECT_NEAR(uv.y(), cam.cy, 1e-6);
  c.Orbit(0, 1e6, 0.01);
  EXPECT_LT(c.pitch_rad, 1.56);
  c.Zoom(1e-6);
  EXPECT_DOUBLE_EQ(c.distance_m, c.min_distance_m);
  // a pan moves the target in the view plane, not along the view
  const Eigen::Vector3d before = c.target_m, view = (c.target_m - c.Eye()).normalized();
  c.Pan(10, 5, 0.01);
  EXPECT_GT((c.target_m - before).norm(), 1e-4);
  EXPECT_NEAR((c.target_m - before).dot(view), 0.0, 1e-9);
}

TEST(PushGrid, CellsRoundTripAndMatchEnginePushLayout) {
  PushGrid g;  // 21 x 31 cells of 0.01, cell (0, 0) centred at (0.40, -0.15)
  EXPECT_TRUE(g.CellCentre(0, 0).isApprox(Eigen::Vector2d(0.40, -0.15)));
  EXPECT_TRUE(g.CellCentre(20, 30).isApprox(Eigen::Vector2d(0.60, 0.15)));
  int ix = -1, iy = -1;
  ASSERT_TRUE(g.CellOf({0.4549, 0.0049}, &ix, &iy));
  EXPECT_EQ(ix, 5);
  EXPECT_EQ(iy, 15);
  EXPECT_FALSE(g.CellOf({0.39, 0.0}, &ix, &iy));
  EXPECT_FALSE(g.CellOf({0.50, 0.156}, &ix, &iy));
  for (int i : {0, 7, 20}) {
    for (int j : {0, 13, 30}) {
      ASSERT_TRUE(g.CellOf(g.CellCentre(i, j), &ix, &iy));
      EXPECT_EQ(ix, i);
      EXPECT_EQ(iy, j);
    }
  }
}

TEST(ImageOnScreen, WorldAndScreenRoundTripWithImageLayout) {
  ImageOnScreen im{100, 50, 380, 260, {0.37, -0.19}, {0.63, 0.19}};
  // row 0 (top) is the largest x, column 0 (left) the largest y
  const Eigen::Vector2f top_left = im.ToScreen({0.63, 0.19});
  EXPECT_NEAR(top_left.x(), 100, 1e-4);
  EXPECT_NEAR(top_left.y(), 50, 1e-4);
  const Eigen::Vector2f centre = im.ToScreen({0.50, 0.0});
  EXPECT_NEAR(centre.x(), 290, 1e-3);
  EXPECT_NEAR(centre.y(), 180, 1e-3);
  EXPECT_TRUE(im.ToWorld(centre.x(), centre.y()).isApprox(Eigen::Vector2d(0.50, 0.0), 1e-6));
}

}  // namespace
}  // namespace pushtamp::ui
