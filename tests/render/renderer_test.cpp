#include "engine/render/renderer.h"

#include <cmath>
#include <numbers>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/render/scene_draw.h"
#include "engine/render/shader.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/world.h"
#include "tests/render/gl_fixture.h"
#include "tests/support/test_support.h"

namespace pushtamp::render {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

DrawItem Cube(Renderer& r, const Eigen::Vector3d& centre, double edge, double yaw, std::uint32_t id,
              const Eigen::Vector4f& rgba = {0.9f, 0.1f, 0.1f, 1.0f}) {
  DrawItem item;
  item.mesh = r.unit_box();
  item.X_WM = Eigen::Translation3d(centre) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  item.scale_M = Eigen::Vector3f::Constant(static_cast<float>(edge));
  item.rgba = rgba;
  item.body_id = id;
  return item;
}

DrawItem Floor(Renderer& r, std::uint32_t id) {
  DrawItem item;
  item.mesh = r.unit_box();
  item.X_WM = Eigen::Translation3d(0.5, 0.0, -0.005) * Eigen::Isometry3d::Identity();
  item.scale_M = Eigen::Vector3f(2.0f, 2.0f, 0.01f);
  item.rgba = {0.5f, 0.5f, 0.5f, 1.0f};
  item.body_id = id;
  return item;
}

Camera TopCamera(int w, int h) {
  return Camera::Perspective(w, h, 65.0 * kDeg, 0.1, 1.0, LookAt({0.5, 0.0, 0.5}, {0.5, 0.0, 0.0}, {1.0, 0.0, 0.0}));
}

TEST(Renderer, FlatColoursAndBodyIdsLandWhereTheCameraProjectsThem) {
  Renderer& r = testing::SharedRenderer();
  const Camera camera = Camera::Orthographic(64, 64, 0.32, 0.05, 1.0,
                                             LookAt({0.5, 0.0, 0.5}, {0.5, 0.0, 0.0}, {1.0, 0.0, 0.0}));
  std::unique_ptr<OffscreenTarget> target;
  DrawOptions flat;
  flat.shade = false;
  // a 0.1 m cube at the centre: 20 x 20 pixels at 5 mm a pixel
  const Frame frame = RenderFrame(r, &target, {Floor(r, 1), Cube(r, {0.5, 0.0, 0.05}, 0.1, 0.0, 7, {0.8f, 0.2f, 0.4f, 1.0f})}, camera,
                                  {0, 0, 1}, flat);
  ASSERT_EQ(frame.body_id.size(), 64u * 64u);
  int cube_pixels = 0;
  for (int v = 0; v < 64; ++v) {
    for (int u = 0; u < 64; ++u) {
      const size_t i = static_cast<size_t>(v) * 64 + u;
      const bool inside = u >= 22 && u < 42 && v >= 22 && v < 42;
      EXPECT_EQ(frame.body_id[i], inside ? 7u : 1u) << u << "," << v;
      if (frame.body_id[i] == 7u) {
        ++cube_pixels;
        EXPECT_EQ(frame.rgb[3 * i + 0], 204);  // 0.8 * 255, exact
        EXPECT_EQ(frame.rgb[3 * i + 1], 51);
        EXPECT_EQ(frame.rgb[3 * i + 2], 102);
        // the top face is 0.4 m below an orthographic camera at 0.5
        EXPECT_NEAR(frame.depth_m[i], 0.4, 1e-5);
      }
    }
  }
  EXPECT_EQ(cube_pixels, 400);
}

TEST(Renderer, ImageOrientationMatchesTheCameraFrame) {
  Renderer& r = testing::SharedRenderer();
  const Camera camera = TopCamera(80, 60);
  std::unique_ptr<OffscreenTarget> target;
  // one cube towards +x (far, top of the image), one towards +y (left)
  const Frame frame = RenderFrame(r, &target, {Cube(r, {0.65, 0.0, 0.025}, 0.05, 0.0, 2),
                                               Cube(r, {0.5, 0.2, 0.025}, 0.05, 0.0, 3)},
                                  camera, {1, 1, 1});
  for (std::uint32_t id : {2u, 3u}) {
    double su = 0, sv = 0;
    int n = 0;
    for (int v = 0; v < 60; ++v)
      for (int u = 0; u < 80; ++u)
        if (frame.body_id[v * 80 + u] == id) su += u, sv += v, ++n;
    ASSERT_GT(n, 0);
    const Eigen::Vector3d c_W = id == 2u ? Eigen::Vector3d(0.65, 0.0, 0.05) : Eigen::Vector3d(0.5, 0.2, 0.05);
    const Eigen::Vector2d uv = camera.Project(camera.X_WC.inverse() * c_W);
    EXPECT_NEAR(su / n, uv.x(), 1.0) << id;
    EXPECT_NEAR(sv / n, uv.y(), 1.0) << id;
  }
}

TEST(Renderer, CubeTopDepthMatchesGeometryWithin2mm) {
  Renderer& r = testing::SharedRenderer();
  const Camera camera = TopCamera(320, 240);
  std::unique_ptr<OffscreenTarget> target;
  std::vector<DrawItem> items{Floor(r, 1)};
  const std::vector<Eigen::Vector3d> centres{{0.5, 0.0, 0.025}, {0.6, 0.12, 0.025}, {0.42, -0.15, 0.025}};
  for (size_t i = 0; i < centres.size(); ++i) items.push_back(Cube(r, centres[i], 0.05, 0.3 * i, 10 + i));
  const Frame frame = RenderFrame(r, &target, items, camera, {1, 1, 1});
  int top_pixels = 0;
  double worst = 0.0;
  for (int v = 0; v < camera.height_px; ++v) {
    for (int u = 0; u < camera.width_px; ++u) {
      const size_t i = static_cast<size_t>(v) * camera.width_px + u;
      if (frame.body_id[i] < 10) continue;
      // the ray's intersection with the top plane z = 0.05 of that cube
      Eigen::Vector3d o, d;
      camera.PixelRay(u, v, &o, &d);
      const double s = (0.05 - o.z()) / d.z();
      const Eigen::Vector3d p_W = o + s * d;
      const Eigen::Vector3d c = centres[frame.body_id[i] - 10];
      const double yaw = 0.3 * (frame.body_id[i] - 10);
      const Eigen::Vector2d local = Eigen::Rotation2Dd(-yaw) * Eigen::Vector2d(p_W.x() - c.x(), p_W.y() - c.y());
      if (local.cwiseAbs().maxCoeff() > 0.025 - 0.002) continue;  // sides and edges
      const double expected = (camera.X_WC.inverse() * p_W).z();
      worst = std::max(worst, std::abs(frame.depth_m[i] - expected));
      ++top_pixels;
    }
  }
  EXPECT_GT(top_pixels, 1000);
  EXPECT_LE(worst, 0.002);
  // in fact far better than the 2 mm asked for
  EXPECT_LE(worst, 0.0002);
}

TEST(Renderer, DepthAgreesWithBulletRayCastsAt100RandomPixels) {
  Renderer& r = testing::SharedRenderer();
  const scene::Scene scene = scene::GenerateUniform(6, 11, scene::DefaultGeneratorConfig());
  SceneDrawOptions options;
  options.plate = false;
  const SceneDrawList list = BuildSceneDrawList(r, scene, options);
  const Camera camera = TopCamera(320, 240);
  std::unique_ptr<OffscreenTarget> target;
  const Frame frame = RenderFrame(r, &target, list.items, camera, {1, 1, 1});

  sim::World world(scene, nullptr);
  std::mt19937 rng(5);
  // pixels over the bin and its walls, where the scene has something to hit
  std::uniform_int_distribution<int> pu(40, 280), pv(30, 210);
  int block_hits = 0, wall_hits = 0;
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    const int u = pu(rng), v = pv(rng);
    Eigen::Vector3d o, d;
    camera.PixelRay(u, v, &o, &d);
    const auto hit = world.RayCast(o, o + 2.0 * d);
    ASSERT_TRUE(hit.has_value()) << u << "," << v;
    const double ray_depth = (camera.X_WC.inverse() * hit->p_W).z();
    const float depth = frame.depth_m[static_cast<size_t>(v) * camera.width_px + u];
    const std::string& drawn = list.body_names[frame.body_id[static_cast<size_t>(v) * camera.width_px + u]];
    // bullet keeps a collision margin; both see the same body except on silhouette edges
    const double err = std::abs(depth - ray_depth);
    if (drawn == hit->body) worst = std::max(worst, err);
    if (drawn.rfind("block", 0) == 0) ++block_hits;
    if (drawn.rfind("wall", 0) == 0) ++wall_hits;
    EXPECT_LE(err, 0.002) << "pixel " << u << "," << v << " drew " << drawn << ", bullet hit " << hit->body;
  }
  EXPECT_GT(block_hits, 5);
  RecordProperty("worst_depth_error_m", std::to_string(worst));
}

TEST(Renderer, SceneDrawListNamesEveryBody) {
  Renderer& r = testing::SharedRenderer();
  const scene::Scene scene = scene::GenerateUniform(4, 3, scene::DefaultGeneratorConfig());
  const SceneDrawList list = BuildSceneDrawList(r, scene);
  EXPECT_EQ(list.body_names[0], "");
  EXPECT_EQ(list.IdOf("floor"), list.floor_id);
  EXPECT_EQ(list.wall_ids.size(), scene.walls.size());
  ASSERT_EQ(list.block_ids.size(), 4u);
  EXPECT_EQ(list.body_names[list.block_ids[2]], scene.blocks[2].name);
  EXPECT_NE(list.plate_id, kNoBody);
  EXPECT_EQ(list.IdOf("no such body"), kNoBody);
}

TEST(Renderer, BadGlslNamesTheShaderFile) {
  testing::SharedRenderer();
  try {
    ShaderProgram::FromSource("#version 330 core\nvoid main() { gl_Position = vec4(0); }\n", "ok.vert",
                              "#version 330 core\nout vec4 c;\nvoid main() { c = undefined_thing; }\n", "broken.frag");
    FAIL() << "compiled";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.frag"), std::string::npos) << e.what();
  }
  // the repository's shaders compile and link
  EXPECT_NO_THROW(ShaderProgram::FromFiles("mesh.vert", "mesh.frag"));
  EXPECT_THROW(ShaderProgram::FromFiles("missing.vert", "mesh.frag"), Error);
}

TEST(Renderer, UnknownMeshHandleIsAnError) {
  Renderer& r = testing::SharedRenderer();
  std::unique_ptr<OffscreenTarget> target;
  DrawItem bad;
  bad.mesh = 9999;
  EXPECT_THROW(RenderFrame(r, &target, {bad}, TopCamera(16, 16), {1, 1, 1}), Error);
}

}  // namespace
}  // namespace pushtamp::render

namespace pushtamp::render {
namespace {

TEST(Renderer, MeshVisualsLoadThroughAssimpOncePerFileAndScale) {
  Renderer& r = testing::SharedRenderer();
  const auto path = ::pushtamp::testing_support::TestTempDir() / "pushtamp_renderer_tet.obj";
  {
    std::ofstream out(path);
    out << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  robot::Shape shape;
  shape.kind = robot::Shape::Kind::kMesh;
  shape.mesh_path = path.string();
  shape.mesh_scale = Eigen::Vector3d::Constant(0.1);
  const int before = r.num_meshes();
  const DrawItem a = ShapeDrawItem(r, shape, Eigen::Isometry3d::Identity(), 3);
  const DrawItem b = ShapeDrawItem(r, shape, Eigen::Isometry3d::Identity(), 3);
  EXPECT_EQ(a.mesh, b.mesh);
  EXPECT_EQ(r.num_meshes(), before + 1);
  shape.mesh_scale = Eigen::Vector3d::Constant(0.2);
  EXPECT_NE(ShapeDrawItem(r, shape, Eigen::Isometry3d::Identity(), 3).mesh, a.mesh);
  // it draws: seen from above, the tetrahedron's apex is 0.1 m up
  const Camera camera = Camera::Orthographic(32, 32, 0.2, 0.05, 1.0, LookAt({0.02, 0.02, 0.5}, {0.02, 0.02, 0}, {1, 0, 0}));
  std::unique_ptr<OffscreenTarget> target;
  const Frame frame = RenderFrame(r, &target, {a}, camera, {1, 1, 1});
  int hits = 0;
  for (std::uint32_t id : frame.body_id) hits += id == 3u;
  EXPECT_GT(hits, 10);
  shape.mesh_path = "/nonexistent/link.stl";
  EXPECT_THROW(ShapeDrawItem(r, shape, Eigen::Isometry3d::Identity(), 3), Error);
}

}  // namespace
}  // namespace pushtamp::render
