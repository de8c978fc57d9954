#include "engine/scene/scene_json.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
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

}  // namespace
}  // namespace pushtamp::scene
