#include "engine/teleop/teleop_script.h"

#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::teleop {
namespace {

namespace fs = std::filesystem;

fs::path Dir() { return testing_support::ProcessTempDir("pushtamp_teleop_script_test_"); }

TEST(TeleopScript, ReadsOneActionALineWithItsLineNumber) {
  const fs::path p = Dir() / "s.jsonl";
  std::ofstream(p) << "# a comment\n{\"type\": \"grasp\"}\n\n   \t\r\n  # indented comment\n"
                   << "{\"type\": \"wait\", \"steps\": 3}\r\n";
  const std::vector<ScriptLine> s = ReadScript(p.string());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].line, 2);
  EXPECT_EQ(s[0].action["type"], "grasp");
  EXPECT_EQ(s[1].line, 6);
  EXPECT_EQ(s[1].action["steps"], 3);
}

TEST(TeleopScript, BadJsonAndMissingFilesNameTheFileAndLine) {
  const fs::path p = Dir() / "bad.jsonl";
  std::ofstream(p) << "{\"type\": \"grasp\"}\n{\"type\": \n";
  try {
    ReadScript(p.string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ":2"), std::string::npos) << e.what();
  }
  try {
    ReadScript((Dir() / "none.jsonl").string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("none.jsonl"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pushtamp::teleop
