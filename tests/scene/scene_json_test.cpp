#include "engine/scene/scene_json.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/scene/object_set.h"
#include "engine/scene/shape_mesh.h"
#include "engine/scene/scene_generators.h"
#include "tests/support/test_support.h"

namespace pushtamp::scene {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Scene Sample() { return GenerateInterlock(6, 11, DefaultGeneratorConfig()); }

std::string ErrorOf(const json& j) {
  try {
    FromJson(j, "s.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SceneJson, RoundTripIsExact) {
  const Scene s = Sample();
  const json j1 = ToJson(s);
  const Scene back = FromJson(json::parse(j1.dump()), "mem");
  EXPECT_EQ(ToJson(back).dump(), j1.dump());
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    EXPECT_EQ(back.blocks[i].p_WB, s.blocks[i].p_WB);
    EXPECT_EQ(back.blocks[i].q_WB.coeffs(), s.blocks[i].q_WB.coeffs());
  }
}

TEST(SceneJson, FileRoundTripIsByteIdentical) {
  const fs::path a = ::pushtamp::testing_support::TestTempDir() / "pushtamp_rt_a.json";
  const fs::path b = ::pushtamp::testing_support::TestTempDir() / "pushtamp_rt_b.json";
  SaveScene(Sample(), a);
  SaveScene(LoadScene(a), b);
  EXPECT_EQ(ReadTextFile(a), ReadTextFile(b));
  fs::remove(a);
  fs::remove(b);
}

TEST(SceneJson, MissingFieldIsNamed) {
  json j = ToJson(Sample());
  j["blocks"][2].erase("mass_kg");
  EXPECT_EQ(ErrorOf(j), "s.json: field 'blocks[2].mass_kg': missing");
}

TEST(SceneJson, WrongTypeIsNamed) {
  json j = ToJson(Sample());
  j["bin"]["wall_height_m"] = "tall";
  EXPECT_EQ(ErrorOf(j), "s.json: field 'bin.wall_height_m': expected a number, got string");
  j = ToJson(Sample());
  j["blocks"][0]["pose"]["p_m"] = json::array({1, 2});
  EXPECT_EQ(ErrorOf(j), "s.json: field 'blocks[0].pose.p_m': expected an array of 3 numbers");
}

TEST(SceneJson, BlockOutsideTheBinIsRejected) {
  json j = ToJson(Sample());
  j["blocks"][1]["pose"]["p_m"] = json::array({0.9, 0.0, 0.025});
  const std::string e = ErrorOf(j);
  EXPECT_NE(e.find("blocks[1].pose.p_m"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the bin"), std::string::npos) << e;
}

// a scene an execution left (a cube fallen off the plate) is saved when asked without the
// placement check, and loads back the same way; the checked save refuses it and keeps the old file
TEST(SceneJson, WhatAnExecutionLeftIsSavedWithoutThePlacementCheck) {
  const fs::path path = ::pushtamp::testing_support::TestTempDir() / "pushtamp_left.json";
  SaveScene(Sample(), path);
  const std::string before = ReadTextFile(path);
  Scene left = Sample();
  left.blocks[1].p_WB = Eigen::Vector3d(0.41, 0.54, 0.025);
  EXPECT_THROW(SaveScene(left, path), Error);
  EXPECT_EQ(ReadTextFile(path), before);
  SaveScene(left, path, /*check_placement=*/false);
  const Scene back = FromJson(ParseJsonFile(path.string()), path.string(), /*check_placement=*/false);
  EXPECT_EQ(back.blocks[1].p_WB, left.blocks[1].p_WB);
  fs::remove(path);
}

TEST(SceneJson, BlockOnThePlateIsAccepted) {
  json j = ToJson(Sample());
  j["blocks"][1]["pose"]["p_m"] = json::array({0.0, 0.5, 0.027});
  EXPECT_EQ(ErrorOf(j), "");
}

TEST(SceneJson, UnknownSchemaVersionIsRejected) {
  json j = ToJson(Sample());
  j["schema_version"] = 99;
  EXPECT_NE(ErrorOf(j).find("field 'schema_version': unknown version 99"), std::string::npos);
}

TEST(SceneJson, NonUnitQuaternionAndDuplicateNamesAreRejected) {
  json j = ToJson(Sample());
  j["blocks"][0]["pose"]["q_wxyz"] = json::array({1, 1, 0, 0});
  EXPECT_NE(ErrorOf(j).find("blocks[0].pose.q_wxyz"), std::string::npos);
  j = ToJson(Sample());
  j["blocks"][1]["name"] = j["blocks"][0]["name"];
  EXPECT_NE(ErrorOf(j).find("blocks[1].name': duplicate name"), std::string::npos);
}

TEST(SceneJson, SyntaxErrorNamesFileAndLine) {
  const fs::path p = ::pushtamp::testing_support::TestTempDir() / "pushtamp_syntax.json";
  std::ofstream(p) << "{\n \"schema_version\": 1,\n \"bin\": {,\n}\n";
  try {
    LoadScene(p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ":3:"), std::string::npos) << e.what();
  }
  fs::remove(p);
}

TEST(SceneJson, MissingFileIsNamed) {
  try {
    LoadScene("/nonexistent/scene.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.json"), std::string::npos);
  }
}

TEST(SceneJson, InvalidSceneIsNotSavedAndOldFileSurvives) {
  const fs::path p = ::pushtamp::testing_support::TestTempDir() / "pushtamp_keep.json";
  SaveScene(Sample(), p);
  const std::string before = ReadTextFile(p);
  Scene bad = Sample();
  bad.blocks[0].p_WB.x() = 3.0;
  EXPECT_THROW(SaveScene(bad, p), Error);
  EXPECT_EQ(ReadTextFile(p), before);
  fs::remove(p);
}

// the sample with block 0 a lying cylinder and block 1 the bowl
Scene ShapedSample() {
  Scene s = Sample();
  SetCylinder(s.blocks[0], 0.02, 0.06);
  s.blocks[0].q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  s.blocks[0].p_WB.z() = 0.02;
  const ObjectSet set = DefaultObjectSet();
  const ObjectSpec& bowl = set.Find("bowl");
  const Eigen::Vector3d p = s.blocks[1].p_WB;
  s.blocks[1] = MakeObject(bowl, s.blocks[1].name, Eigen::Isometry3d(Eigen::Translation3d(p.x(), p.y(), 0.015)));
  return s;
}

TEST(SceneJson, ABoxesOnlySceneIsWrittenAsVersion1AndOneWithShapesAsVersion2) {
  EXPECT_EQ(ToJson(Sample())["schema_version"], 1);
  EXPECT_FALSE(ToJson(Sample())["blocks"][0].contains("shape"));
  const json j = ToJson(ShapedSample());
  EXPECT_EQ(j["schema_version"], 2);
  EXPECT_EQ(j["blocks"][0]["shape"], json::parse(R"({"kind": "cylinder", "radius_m": 0.02, "length_m": 0.06})"));
  EXPECT_EQ(j["blocks"][1]["shape"], json::parse(R"({"kind": "mesh", "file": "objects/bowl.obj"})"));
  EXPECT_FALSE(j["blocks"][0].contains("size_m"));
  EXPECT_EQ(j["blocks"][2]["size_m"], json::parse("[0.05, 0.05, 0.05]"));  // boxes as version 1 writes them
}

TEST(SceneJson, ShapesRoundTripExactlyThroughAFile) {
  const fs::path a = ::pushtamp::testing_support::TestTempDir() / "pushtamp_shapes_a.json";
  const fs::path b = ::pushtamp::testing_support::TestTempDir() / "pushtamp_shapes_b.json";
  SaveScene(ShapedSample(), a);
  const Scene back = LoadScene(a);
  ASSERT_EQ(back.blocks[0].shape.kind, Shape::Kind::kCylinder);
  EXPECT_EQ(back.blocks[0].shape.radius_m, 0.02);
  EXPECT_EQ(back.blocks[0].shape.length_m, 0.06);
  EXPECT_EQ(back.blocks[0].size_m, Eigen::Vector3d(0.04, 0.04, 0.06));
  ASSERT_EQ(back.blocks[1].shape.kind, Shape::Kind::kMesh);
  ASSERT_TRUE(back.blocks[1].shape.mesh);
  EXPECT_EQ(back.blocks[1].shape.mesh->parts.size(), 17u);
  EXPECT_TRUE(back.blocks[2].is_box());
  SaveScene(back, b);
  EXPECT_EQ(ReadTextFile(a), ReadTextFile(b));
}

TEST(SceneJson, AMeshBesideTheSceneFileIsFoundThere) {
  const fs::path dir = ::pushtamp::testing_support::TestTempDir() / "scene_with_mesh";
  fs::create_directories(dir);
  fs::copy_file(AssetPath("objects/wedge.obj"), dir / "my_wedge.obj", fs::copy_options::overwrite_existing);
  json j = ToJson(ShapedSample());
  j["blocks"][1]["shape"]["file"] = "my_wedge.obj";
  std::ofstream(dir / "s.json") << j.dump(2);
  const Scene s = LoadScene(dir / "s.json");
  ASSERT_TRUE(s.blocks[1].shape.mesh);
  EXPECT_EQ(s.blocks[1].shape.mesh->file, dir / "my_wedge.obj");
  EXPECT_EQ(s.blocks[1].shape.mesh_file, "my_wedge.obj");
}

TEST(SceneJson, BadShapeFieldsAreNamed) {
  const json good = ToJson(ShapedSample());
  EXPECT_EQ(ErrorOf(good), "");
  json j = good;
  j["blocks"][0]["shape"]["kind"] = "sphere";
  EXPECT_EQ(ErrorOf(j), "s.json: field 'blocks[0].shape.kind': unknown shape 'sphere' (box, cylinder or mesh)");
  j = good;
  j["blocks"][0]["shape"].erase("radius_m");
  EXPECT_EQ(ErrorOf(j), "s.json: field 'blocks[0].shape.radius_m': missing");
  j = good;
  j["blocks"][0]["shape"]["length_m"] = -0.01;
  EXPECT_NE(ErrorOf(j).find("s.json: field 'blocks[0].shape.length_m': "), std::string::npos) << ErrorOf(j);
  j = good;
  j["blocks"][0]["size_m"] = {0.04, 0.04, 0.06};
  EXPECT_EQ(ErrorOf(j), "s.json: field 'blocks[0].size_m': an object with a shape gives its size in the shape, not here");
  j = good;
  j["blocks"][1]["shape"]["file"] = "objects/no_such.obj";
  EXPECT_EQ(ErrorOf(j).rfind("s.json: field 'blocks[1].shape.file': mesh file 'objects/no_such.obj' not found", 0), 0u)
      << ErrorOf(j);
  j = good;
  j["schema_version"] = 1;
  EXPECT_EQ(ErrorOf(j), "s.json: field 'blocks[0].shape': a shape needs schema_version 2 (this file is version 1)");
  j = good;
  j["walls"][0]["shape"] = {{"kind", "cylinder"}, {"radius_m", 0.02}, {"length_m", 0.05}};
  j["walls"][0].erase("size_m");
  EXPECT_EQ(ErrorOf(j), "s.json: field 'walls[0].shape': a wall must be a box");
  j = good;
  j["blocks"][0]["shape"] = "cylinder";
  EXPECT_EQ(ErrorOf(j), "s.json: field 'blocks[0].shape': expected an object");
}

TEST(SceneJson, AMalformedMeshFileIsNamedWithItsField) {
  const fs::path bad = ::pushtamp::testing_support::TestTempDir() / "malformed.obj";
  std::ofstream(bad) << "v 0 0 0\nv 1 0 0\nf 1 2 9\n";
  json j = ToJson(ShapedSample());
  j["blocks"][1]["shape"]["file"] = bad.string();
  EXPECT_EQ(ErrorOf(j).rfind("s.json: field 'blocks[1].shape.file': " + bad.string() + ": ", 0), 0u) << ErrorOf(j);
}

TEST(SceneJson, AShapeIsPlacedByItsTrueHeight) {
  // a lying cylinder's centre is at its radius: on the floor; sunk below it, it is not
  Scene s = ShapedSample();
  EXPECT_NO_THROW(Validate(s, "s.json"));
  s.blocks[0].p_WB.z() = -0.03;
  EXPECT_NE(ErrorOf(ToJson(s)).find("field 'blocks[0].pose.p_m': height"), std::string::npos) << ErrorOf(ToJson(s));
}

}  // namespace
}  // namespace pushtamp::scene
