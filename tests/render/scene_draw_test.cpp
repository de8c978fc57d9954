// every kind of object drawn in its true shape: the binary top view's footprint of each
#include "engine/render/scene_draw.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "engine/perception/observer.h"
#include "engine/scene/object_set.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/shape_mesh.h"
#include "tests/render/gl_fixture.h"

namespace pushtamp::render {
namespace {

const scene::ObjectSet& DrawnObjects() {
  static const scene::ObjectSet set = scene::DefaultObjectSet();
  return set;
}

// 1 mm cells over the bin interior, by the grid cameras
perception::Observer& FineObserver() {
  testing::SharedContext();
  static perception::Observer* observer = [] {
    perception::ObservationConfig c = perception::DefaultObservationConfig();
    c.sampling = perception::Sampling::kGridCameras;
    c.rows = 260;
    c.cols = 380;
    c.read_rgb = false;
    // the top view tests the lowest height of its search, which lies within a step above
    // min_height_m: half-millimetre steps make that exact to 0.5 mm
    c.top_view.step_m = 0.0005;
    return new perception::Observer(c);
  }();
  return *observer;
}

// the object resting on the floor at the bin centre, turned by R, then 0.3 rad about the vertical
scene::Scene Resting(const scene::ObjectSpec& spec, const Eigen::Matrix3d& R) {
  scene::Scene s = scene::GenerateUniform(0, 0, scene::DefaultGeneratorConfig());
  const Eigen::Matrix3d R_W = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
  scene::Box b = scene::MakeObject(spec, "block_0", Eigen::Isometry3d(R_W));
  b.p_WB = Eigen::Vector3d(0.5, 0.0, -scene::HeightRange_W(b).first);
  s.blocks = {b};
  return s;
}

double SeenArea_m2(const scene::Scene& s) {
  const perception::Observation o = FineObserver().Observe(s);
  return cv::countNonZero(o.objects) * o.object_grid.cell_area_m2();
}

double RegularPolygonArea_m2(int n, double circumradius_m) { return 0.5 * n * circumradius_m * circumradius_m * std::sin(2 * M_PI / n); }

// what the top view shows of each object standing in its own frame: where a surface stands at
// least min_height_m above the floor (scripts/make_objects.py's dimensions)
double StandingFootprint_m2(const scene::ObjectSpec& o, double min_height_m) {
  if (o.kind == scene::Shape::Kind::kBox) return o.size_m.x() * o.size_m.y();
  if (o.kind == scene::Shape::Kind::kCylinder) return M_PI * o.radius_m * o.radius_m;
  const std::map<std::string, double> mesh = {
      {"prism_hex", std::sqrt(3.0) / 2.0 * 0.05 * 0.05},
      {"prism_tri", std::sqrt(3.0) / 4.0 * 0.06 * 0.06},
      {"l_shape", 0.07 * 0.025 + 0.025 * 0.025},
      // the ramp's low end is under min_height_m
      {"wedge", 0.07 * 0.05 * (1.0 - min_height_m / 0.035)},
      // the rim's ring, down to where the inner wall is min_height_m high (inside: the floor, 5 mm)
      {"bowl", RegularPolygonArea_m2(16, 0.035) -
                   RegularPolygonArea_m2(16, 0.025 + 0.01 * min_height_m / 0.03 - 0.005)},
  };
  return mesh.at(o.name);
}

TEST(SceneDraw, EveryObjectStandingShowsItsFootprintInTheBinaryImage) {
  // the height the search tests last: within a step above min_height_m, taken in the middle
  const perception::TopViewOptions& top = FineObserver().config().top_view;
  const double min_height_m = top.min_height_m + 0.5 * top.step_m;
  for (const scene::ObjectSpec& spec : DrawnObjects().objects) {
    const double want = StandingFootprint_m2(spec, min_height_m);
    EXPECT_NEAR(SeenArea_m2(Resting(spec, Eigen::Matrix3d::Identity())), want, 0.04 * want) << spec.name;
  }
}

TEST(SceneDraw, ALyingCylinderShowsItsLengthTimesItsDiameter) {
  const Eigen::Matrix3d lying = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (const char* name : {"cylinder_can", "cylinder_rod"}) {
    const scene::ObjectSpec& spec = DrawnObjects().Find(name);
    const double want = spec.length_m * 2.0 * spec.radius_m;
    EXPECT_NEAR(SeenArea_m2(Resting(spec, lying)), want, 0.04 * want) << name;
  }
}

TEST(SceneDraw, AnObjectIsDrawnAsItsShape) {
  Renderer& renderer = testing::SharedRenderer();
  const scene::Scene can = Resting(DrawnObjects().Find("cylinder_can"), Eigen::Matrix3d::Identity());
  const DrawItem c = ObjectDrawItem(renderer, can.blocks[0], Eigen::Vector4f::Ones(), 7);
  EXPECT_EQ(c.mesh, renderer.unit_cylinder());
  EXPECT_EQ(c.scale_M, Eigen::Vector3f(0.03f, 0.03f, 0.07f));
  EXPECT_EQ(c.body_id, 7u);
  const scene::Scene bowl = Resting(DrawnObjects().Find("bowl"), Eigen::Matrix3d::Identity());
  const DrawItem b = ObjectDrawItem(renderer, bowl.blocks[0], Eigen::Vector4f::Ones(), 8);
  EXPECT_EQ(b.mesh, renderer.MeshFromFile(bowl.blocks[0].shape.mesh->file));
  EXPECT_TRUE(b.X_WM.isApprox(bowl.blocks[0].X_WB()));
}

}  // namespace
}  // namespace pushtamp::render
