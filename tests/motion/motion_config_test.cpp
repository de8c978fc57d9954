#include "engine/motion/motion_config.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::motion {
namespace {

TEST(MotionConfig, DefaultsLoad) {
  const MotionConfig c = DefaultMotionConfig();
  EXPECT_EQ(c.planner, "RRTConnect");
  EXPECT_GT(c.validity_resolution_rad, 0.0);
}

TEST(MotionConfig, UnknownPlannerIsNamed) {
  const auto path = ::pushtamp::testing_support::TestTempDir() / "pushtamp_motion_bad.json";
  std::ofstream(path) << R"({"planner": "Teleport"})";
  try {
    LoadMotionConfig(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("field 'planner': unknown planner 'Teleport'"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pushtamp::motion
