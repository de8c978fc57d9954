// bullet with every kind of object: boxes, cylinders and the object set's meshes
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "engine/scene/object_set.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/shape_mesh.h"
#include "engine/sim/scene_census.h"
#include "engine/sim/world.h"

namespace pushtamp::sim {
namespace {

const scene::ObjectSet& Objects() {
  static const scene::ObjectSet set = scene::DefaultObjectSet();
  return set;
}

// an empty bin with one object, its frame at X_WB
scene::Scene OneObject(const scene::ObjectSpec& spec, const Eigen::Isometry3d& X_WB) {
  scene::Scene s = scene::GenerateUniform(0, 0, scene::DefaultGeneratorConfig());
  s.blocks = {scene::MakeObject(spec, "block_0", X_WB)};
  return s;
}

// the object's frame over the bin centre, dropped from 1 cm with its bottom level, turned
// by `R` (its lowest point 1 cm above the floor)
Eigen::Isometry3d DropPose(const scene::ObjectSpec& spec, const Eigen::Matrix3d& R) {
  scene::Box b = scene::MakeObject(spec, "probe", Eigen::Isometry3d(R));
  const double bottom = scene::HeightRange_W(b).first;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = Eigen::Vector3d(0.5, 0.0, 0.01 - bottom);
  return X;
}

struct Rest {
  bool settled = false;
  double bottom_m = 0.0, top_m = 0.0, tilt_rad = 0.0, moved_xy_m = 0.0;
};

Rest DropAndSettle(const scene::ObjectSpec& spec, const Eigen::Matrix3d& R) {
  scene::Scene s = OneObject(spec, DropPose(spec, R));
  const Eigen::Vector3d p0 = s.blocks[0].p_WB;
  World world(s, nullptr);
  Rest r;
  r.settled = world.Settle(3.0).settled;
  world.ReadBack(s);
  const scene::Box& b = s.blocks[0];
  std::tie(r.bottom_m, r.top_m) = scene::HeightRange_W(b);
  // how far its frame's z turned from where it started (a turn about the vertical is no tilt)
  const Eigen::Vector3d z0 = R.col(2), z1 = b.q_WB * Eigen::Vector3d::UnitZ();
  r.tilt_rad = std::acos(std::clamp(z0.dot(z1), -1.0, 1.0));
  r.moved_xy_m = (b.p_WB - p0).head<2>().norm();
  return r;
}

TEST(WorldShapes, EveryObjectOfTheSetComesToRestOnTheFloor) {
  for (const scene::ObjectSpec& spec : Objects().objects) {
    const Rest r = DropAndSettle(spec, Eigen::Matrix3d::Identity());
    EXPECT_TRUE(r.settled) << spec.name;
    EXPECT_NEAR(r.bottom_m, 0.0, 5e-4) << spec.name;
    EXPECT_NEAR(r.top_m, spec.size_m.z(), 1e-3) << spec.name;
    EXPECT_LT(r.tilt_rad, 0.02) << spec.name;
    EXPECT_LT(r.moved_xy_m, 0.005) << spec.name;
  }
}

TEST(WorldShapes, ACylinderLyingOnItsSideRestsOnTheFloorAtItsRadius) {
  const Eigen::Matrix3d lying = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (const char* name : {"cylinder_can", "cylinder_rod", "prism_hex"}) {
    const scene::ObjectSpec& spec = Objects().Find(name);
    const Rest r = DropAndSettle(spec, lying);
    EXPECT_TRUE(r.settled) << name;
    EXPECT_NEAR(r.bottom_m, 0.0, 1e-3) << name;
    // a cylinder may roll about its own axis; it stays lying: its top is its width above the floor
    EXPECT_NEAR(r.top_m, std::string(name) == "prism_hex" ? spec.size_m.y() : spec.size_m.x(), 1e-3) << name;
  }
}

TEST(WorldShapes, BulletGetsOneConvexShapeForAConvexObjectAndThePartsOfTheBowl) {
  for (const scene::ObjectSpec& spec : Objects().objects) {
    const scene::Scene s = OneObject(spec, DropPose(spec, Eigen::Matrix3d::Identity()));
    const World world(s, nullptr);
    EXPECT_EQ(world.ConvexParts("block_0"), spec.kind == scene::Shape::Kind::kMesh ? spec.convex_parts : 1) << spec.name;
  }
  EXPECT_GT(Objects().Find("bowl").convex_parts, 1);
}

TEST(WorldShapes, ACubeInTheBowlRestsInsideItAboveItsFloorAndBelowItsRim) {
  const scene::ObjectSpec& bowl = Objects().Find("bowl");
  scene::Scene s = OneObject(bowl, DropPose(bowl, Eigen::Matrix3d::Identity()));
  s.blocks[0].p_WB.z() -= 0.01;  // on the floor
  const double bowl_bottom_m = scene::HeightRange_W(s.blocks[0]).first;
  ASSERT_NEAR(bowl_bottom_m, 0.0, 1e-9);
  const double floor_top_m = 0.005, rim_m = 0.03;  // scripts/make_objects.py's bowl
  // a 2 cm cube released 5 mm over the bowl's inner floor, 4 mm off its centre
  scene::Box cube;
  cube.name = "block_1";
  cube.size_m = Eigen::Vector3d::Constant(0.02);
  cube.mass_kg = 0.05;
  cube.friction = 0.6;
  cube.p_WB = Eigen::Vector3d(0.504, 0.0, floor_top_m + 0.005 + 0.01);
  s.blocks.push_back(cube);
  World world(s, nullptr);
  EXPECT_TRUE(world.Settle(3.0).settled);
  world.ReadBack(s);
  const auto [cube_bottom_m, cube_top_m] = scene::HeightRange_W(s.blocks[1]);
  EXPECT_GT(cube_bottom_m, floor_top_m - 1e-3);
  EXPECT_LT(cube_bottom_m, floor_top_m + 2e-3);
  EXPECT_LT(cube_top_m, rim_m);
  // inside the rim: its centre nearer the bowl's axis than the rim's inner radius less half the cube
  const double rim_inner_radius_m = 0.03;
  EXPECT_LT((s.blocks[1].p_WB - s.blocks[0].p_WB).head<2>().norm(), rim_inner_radius_m - 0.01);
  EXPECT_NEAR(scene::HeightRange_W(s.blocks[0]).first, 0.0, 1e-3);  // the bowl still on the floor
}

TEST(WorldShapes, TheCensusRefusesAShapeItCannotJudge) {
  const scene::ObjectSpec& can = Objects().Find("cylinder_can");
  const scene::Scene s = OneObject(can, DropPose(can, Eigen::Matrix3d::Identity()));
  try {
    Census(s);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "census: block 'block_0' is a cylinder; the census knows boxes only");
  }
}

TEST(WorldShapes, ACylinderWithACubesBoundsKeepsItsFrame) {
  // 2 r = length: its bounding box is a cube, but it has not a cube's symmetries
  scene::Box c;
  scene::SetCylinder(c, 0.025, 0.05);
  c.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX()));
  EXPECT_EQ(CanonicalCubeFrame(c).q_WB.coeffs(), c.q_WB.coeffs());
}

}  // namespace
}  // namespace pushtamp::sim
