#include "engine/scene/object_set.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/scene/shape_mesh.h"
#include "tests/support/test_support.h"

namespace pushtamp::scene {
namespace {

namespace fs = std::filesystem;

// a panda hand opens 8 cm
constexpr double kHandOpening_m = 0.08;

TEST(ObjectSet, TheSetHoldsEveryKindTheIssueAsksForAndEachFitsTheHand) {
  const ObjectSet set = DefaultObjectSet();
  ASSERT_GE(set.objects.size(), 12u);
  std::set<std::string> names;
  int boxes = 0, cylinders = 0;
  std::set<std::string> box_proportions;
  for (const ObjectSpec& o : set.objects) {
    names.insert(o.name);
    EXPECT_GT(o.mass_kg, 0.0) << o.name;
    EXPECT_GT(o.friction, 0.0) << o.name;
    // the hand closes across its smallest horizontal extent
    EXPECT_LE(std::min(o.size_m.x(), o.size_m.y()), kHandOpening_m - 0.005) << o.name;
    if (o.kind == Shape::Kind::kBox) {
      ++boxes;
      Eigen::Vector3d s = o.size_m;
      std::sort(s.data(), s.data() + 3);
      box_proportions.insert(std::to_string(static_cast<int>(100 * s.y() / s.x())) + ":" +
                             std::to_string(static_cast<int>(100 * s.z() / s.x())));
    }
    if (o.kind == Shape::Kind::kCylinder) ++cylinders;
    if (o.kind == Shape::Kind::kMesh) {
      EXPECT_EQ(LoadShapeMesh(AssetPath(o.mesh_file))->parts.size(), static_cast<size_t>(o.convex_parts)) << o.name;
    }
  }
  EXPECT_GE(box_proportions.size(), 3u);
  EXPECT_GE(cylinders, 2);
  for (const char* n : {"prism_hex", "prism_tri", "l_shape", "wedge", "bowl"}) EXPECT_TRUE(names.count(n)) << n;
  EXPECT_GT(set.Find("bowl").convex_parts, 1);
  EXPECT_EQ(set.Find("l_shape").convex_parts, 2);
  EXPECT_EQ(set.Find("bowl").mesh_file, "objects/bowl.obj");
}

TEST(ObjectSet, MakeObjectGivesTheShapeItsSizeMassAndFriction) {
  const ObjectSet set = DefaultObjectSet();
  const Box can = MakeObject(set.Find("cylinder_can"), "block_0", Eigen::Isometry3d::Identity());
  EXPECT_EQ(can.shape.kind, Shape::Kind::kCylinder);
  EXPECT_EQ(can.shape.radius_m, 0.03);
  EXPECT_EQ(can.size_m, Eigen::Vector3d(0.06, 0.06, 0.07));
  EXPECT_EQ(can.mass_kg, set.Find("cylinder_can").mass_kg);
  const Box bowl = MakeObject(set.Find("bowl"), "block_1", Eigen::Isometry3d::Identity());
  ASSERT_TRUE(bowl.shape.mesh);
  EXPECT_EQ(bowl.shape.mesh->parts.size(), 17u);
  EXPECT_NEAR(bowl.size_m.z(), 0.03, 1e-6);  // assimp reads floats
  const Box flat = MakeObject(set.Find("box_flat"), "block_2", Eigen::Isometry3d::Identity());
  EXPECT_TRUE(flat.is_box());
  EXPECT_EQ(flat.size_m, Eigen::Vector3d(0.07, 0.05, 0.02));
}

std::string ObjectIndexError(const std::string& objects_json) {
  const fs::path dir = ::pushtamp::testing_support::TestTempDir() / "object_index";
  fs::create_directories(dir);
  fs::copy_file(AssetPath("objects/wedge.obj"), dir / "wedge.obj", fs::copy_options::overwrite_existing);
  const fs::path p = dir / "index.json";
  std::ofstream(p) << "{\"schema_version\": 1, \"objects\": [" << objects_json << "]}\n";
  try {
    LoadObjectSet(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ObjectSet, BadIndexFieldsAreNamed) {
  const std::string dir = (::pushtamp::testing_support::TestTempDir() / "object_index").string();
  const std::string ok_wedge =
      R"({"name": "w", "kind": "mesh", "file": "wedge.obj", "convex_parts": 1, "size_m": [0.07, 0.05, 0.035], "mass_kg": 0.04, "friction": 0.7})";
  EXPECT_EQ(ObjectIndexError(ok_wedge), "");
  EXPECT_EQ(ObjectIndexError(R"({"name": "s", "kind": "sphere", "size_m": [0.05, 0.05, 0.05], "mass_kg": 1, "friction": 1})"),
            dir + "/index.json: field 'objects[0].kind': unknown kind 'sphere' (box, cylinder or mesh)");
  EXPECT_EQ(ObjectIndexError(R"({"name": "c", "kind": "cylinder", "length_m": 0.05, "size_m": [0.05, 0.05, 0.05], "mass_kg": 1, "friction": 1})"),
            dir + "/index.json: field 'objects[0].radius_m': missing");
  const std::string missing = ObjectIndexError(
      R"({"name": "m", "kind": "mesh", "file": "gone.obj", "convex_parts": 1, "size_m": [0.05, 0.05, 0.05], "mass_kg": 1, "friction": 1})");
  EXPECT_EQ(missing, dir + "/index.json: field 'objects[0].file': " + dir + "/gone.obj: mesh file not found");
  const std::string wrong_size = ObjectIndexError(
      R"({"name": "w", "kind": "mesh", "file": "wedge.obj", "convex_parts": 1, "size_m": [0.05, 0.05, 0.035], "mass_kg": 0.04, "friction": 0.7})");
  EXPECT_NE(wrong_size.find("field 'objects[0].size_m': differs from the bounding box of"), std::string::npos) << wrong_size;
  EXPECT_NE(ObjectIndexError(ok_wedge + ", " + ok_wedge).find("field 'objects[1].name': duplicate name 'w'"), std::string::npos);
}

}  // namespace
}  // namespace pushtamp::scene
