// the ros side's messages <-> engine types: depth bytes in both encodings, camera info,
// trajectories, joint states, and the config
#include "engine/ros/ros_convert.h"

#include <cstring>

#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/render/camera.h"
#include "engine/ros/ros_config.h"
#include "engine/ros/ros_io.h"

namespace pushtamp::ros_bridge {
namespace {

std::vector<std::uint8_t> Bytes(const cv::Mat& m, size_t step) {
  std::vector<std::uint8_t> out(step * m.rows, 0);
  for (int v = 0; v < m.rows; ++v) std::memcpy(&out[v * step], m.ptr(v), m.cols * m.elemSize());
  return out;
}

TEST(RosConvert, DepthBytesInBothEncodingsAndPaddedRows) {
  cv::Mat mm(4, 5, CV_16U);
  for (int i = 0; i < 20; ++i) mm.at<std::uint16_t>(i / 5, i % 5) = static_cast<std::uint16_t>(400 + i);
  EXPECT_EQ(cv::norm(DepthFromBytes("16UC1", 5, 4, 10, false, Bytes(mm, 10)), mm, cv::NORM_INF), 0.0);
  // rows padded past width * bytes are read by step
  EXPECT_EQ(cv::norm(DepthFromBytes("16UC1", 5, 4, 12, false, Bytes(mm, 12)), mm, cv::NORM_INF), 0.0);
  cv::Mat m(3, 2, CV_32F, cv::Scalar(0.25f));
  const cv::Mat back = DepthFromBytes("32FC1", 2, 3, 8, false, Bytes(m, 8));
  EXPECT_EQ(back.type(), CV_32F);
  EXPECT_EQ(cv::norm(back, m, cv::NORM_INF), 0.0);
  // big-endian millimetres
  std::vector<std::uint8_t> be = {0x01, 0xC2};  // 450
  EXPECT_EQ(DepthFromBytes("16UC1", 1, 1, 2, true, be).at<std::uint16_t>(0, 0), 450);
}

TEST(RosConvert, BadDepthImagesAreErrorsNamingWhatIsWrong) {
  try {
    DepthFromBytes("rgb8", 2, 2, 6, false, std::vector<std::uint8_t>(12));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rgb8"), std::string::npos);
  }
  EXPECT_THROW(DepthFromBytes("16UC1", 5, 4, 10, false, std::vector<std::uint8_t>(10)), Error);
  EXPECT_THROW(DepthFromBytes("16UC1", 5, 4, 8, false, std::vector<std::uint8_t>(80)), Error);
  EXPECT_THROW(DepthFromBytes("16UC1", 0, 4, 8, false, {}), Error);
}

TEST(RosConvert, CameraInfoGivesTheCameraBack) {
  const render::Camera c = render::Camera::Perspective(640, 480, 65.0 * M_PI / 180.0, 0.1, 1.0,
                                                       render::LookAt({0.5, 0, 0.5}, {0.5, 0, 0}, {1, 0, 0}));
  const render::Camera d = CameraFromInfo(InfoFromCamera(c, "cam"), c.X_WC, 0.1, 1.0);
  EXPECT_EQ(d.width_px, 640);
  EXPECT_EQ(d.height_px, 480);
  EXPECT_DOUBLE_EQ(d.fx, c.fx);
  EXPECT_DOUBLE_EQ(d.cy, c.cy);
  const Eigen::Vector3d p(0.52, 0.03, 0.05);
  EXPECT_LT((d.Project(d.X_WC.inverse() * p) - c.Project(c.X_WC.inverse() * p)).norm(), 1e-9);
  EXPECT_THROW(CameraFromInfo(InfoMsg{}, c.X_WC, 0.1, 1.0), Error);
}

TEST(RosConvert, TrajectoriesCarryTheArmJointsAndTimes) {
  const robot::RobotModel model = robot::RobotModel::LoadDefault();
  const Eigen::VectorXd a = model.FullPositions(Eigen::VectorXd::Zero(7), 0.02);
  Eigen::VectorXd b = a;
  b[model.arm[0]] = 0.5;
  const TrajectoryMsg m = TrajectoryFromPath(model, {a, b}, 0.5);
  ASSERT_EQ(m.names.size(), 7u);
  EXPECT_EQ(m.names[0], "panda_joint1");
  // timed within the panda's limits (engine/execute): half the velocity limit, half the
  // acceleration limit (15 rad/s^2 for joint 1), from rest to rest, 25 points a second
  ASSERT_GT(m.positions.size(), 10u);
  EXPECT_EQ(m.t_s[0], 0.0);
  EXPECT_NEAR(m.positions[0][0], 0.0, 1e-12);
  EXPECT_NEAR(m.positions.back()[0], 0.5, 1e-9);
  const double v = 0.5 * 2.175, acc = 0.5 * 15.0;
  const double expected_s = 2.0 * v / acc + (0.5 - v * v / acc) / v;
  EXPECT_NEAR(m.t_s.back(), expected_s, 1.0 / 240.0);
  for (size_t k = 1; k < m.positions.size(); ++k) {
    const double dt = m.t_s[k] - m.t_s[k - 1];
    ASSERT_GT(dt, 0.0);
    EXPECT_LE(std::abs(m.positions[k][0] - m.positions[k - 1][0]) / dt, v + 1e-6) << "point " << k;
  }
  const motion::JointTrajectory back = TimedFromTrajectory(model, m, 0.03);
  ASSERT_EQ(back.q.size(), m.positions.size());
  EXPECT_NEAR(back.q.back()[model.arm[0]], 0.5, 1e-9);
  EXPECT_NEAR(back.q.back()[model.finger], 0.03, 1e-12);
  TrajectoryMsg missing = m;
  missing.names[3] = "elbow";
  EXPECT_THROW(TimedFromTrajectory(model, missing, 0.0), Error);
  TrajectoryMsg backwards = m;
  backwards.t_s[1] = backwards.t_s[0] - 0.5;
  EXPECT_THROW(TimedFromTrajectory(model, backwards, 0.0), Error);
  // joint states by name, in any order
  JointsMsg j;
  j.names = {"panda_finger_joint1"};
  j.positions = {0.01};
  Eigen::VectorXd q;
  EXPECT_FALSE(ArmFromJoints(model, j, &q));
  for (int i = 7; i >= 1; --i) {
    j.names.push_back("panda_joint" + std::to_string(i));
    j.positions.push_back(0.1 * i);
  }
  ASSERT_TRUE(ArmFromJoints(model, j, &q));
  EXPECT_NEAR(q[0], 0.1, 1e-12);
  EXPECT_NEAR(q[6], 0.7, 1e-12);
}

TEST(RosConfig, DefaultLoadsAndErrorsNameTheField) {
  const RosConfig c = DefaultRosConfig();
  EXPECT_EQ(c.topics.trajectory, "/position_joint_trajectory_controller/command");
  EXPECT_EQ(c.frames.world, "world");
  const std::string path = ::testing::TempDir() + "bad_ros.json";
  std::string text = ReadTextFile(AssetPath("config/ros.json"));
  text.replace(text.find("\"/joint_states\""), 15, "\"joint_states\"");
  WriteTextFileAtomic(path, text);
  try {
    LoadRosConfig(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("topics.joint_states"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pushtamp::ros_bridge
