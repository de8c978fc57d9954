#include "engine/common/json_reader.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp {
namespace {

using nlohmann::json;

using testing_support::ErrorOf;

TEST(JsonReader, NamesFileAndFieldPath) {
  const json j = json::parse(R"({"a": {"b": [1, "x", 3]}, "n": "five"})");
  const JsonReader r(j, "", "cfg.json");
  EXPECT_EQ(ErrorOf([&] { r.Object("a").Numbers("b", 3); }), "cfg.json: field 'a.b': expected an array of 3 numbers");
  EXPECT_EQ(ErrorOf([&] { r.Number("n"); }), "cfg.json: field 'n': expected a number, got string");
  EXPECT_EQ(ErrorOf([&] { r.Number("missing"); }), "cfg.json: field 'missing': missing");
}

TEST(JsonReader, RangeChecks) {
  const json j = json::parse(R"({"neg": -1.0, "zero": 0, "i": 2.5})");
  const JsonReader r(j, "", "c.json");
  EXPECT_NE(ErrorOf([&] { r.Positive("zero"); }).find("must be > 0"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.NonNegative("neg"); }).find("must be >= 0"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.Integer("i"); }).find("expected an integer"), std::string::npos);
  EXPECT_EQ(r.NonNegative("zero"), 0.0);
}

// found by fuzzing (tests/fuzz/regressions/scene): an out-of-range number escaped as nlohmann's
// out_of_range instead of an error naming the file
TEST(JsonReader, NumberTooLargeIsAnErrorNamingTheFile) {
  const auto path = ::pushtamp::testing_support::TestTempDir() / "pushtamp_overflow.json";
  std::ofstream(path) << "{\"a\": -0.03e242036}\n";
  const std::string message = ErrorOf([&] { ParseJsonFile(path.string()); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("number overflow"), std::string::npos) << message;
}

TEST(JsonReader, SyntaxErrorNamesLine) {
  const auto path = ::pushtamp::testing_support::TestTempDir() / "pushtamp_bad.json";
  std::ofstream(path) << "{\n  \"a\": 1,\n  \"b\": ]\n}\n";
  const std::string message = ErrorOf([&] { ParseJsonFile(path.string()); });
  EXPECT_NE(message.find(path.string() + ":3:"), std::string::npos) << message;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pushtamp
