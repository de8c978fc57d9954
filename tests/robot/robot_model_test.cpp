#include "engine/robot/robot_model.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/common/error.h"
#include "tests/support/test_support.h"

namespace pushtamp::robot {
namespace {

TEST(RobotModel, DefaultIsThePanda) {
  const RobotModel m = RobotModel::LoadDefault();
  EXPECT_EQ(m.arm.size(), 7u);
  EXPECT_GE(m.finger, 0);
  const Eigen::VectorXd q_arm = (Eigen::VectorXd(7) << 0.1, 0.2, 0.3, -1.0, 0.5, 1.0, 0.7).finished();
  const Eigen::VectorXd q = m.FullPositions(q_arm, 0.02);
  EXPECT_EQ(m.ArmPositions(q), q_arm);
  EXPECT_DOUBLE_EQ(q[m.finger], 0.02);
}

TEST(RobotModel, UnknownLinkInConfigIsNamed) {
  const auto path = ::pushtamp::testing_support::TestTempDir() / "pushtamp_robot_bad.json";
  std::ofstream(path) << R"({"urdf": "robots/panda/panda.urdf", "base_link": "panda_link0", "tool_link": "nope"})";
  try {
    RobotModel::Load(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("field 'tool_link'"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pushtamp::robot
