// the ros side's messages <-> engine types: depth bytes in both encodings, camera info,
// trajectories, joint states, gripper goals, point clouds, rviz markers and robot_description,
// and the config
#include "engine/ros/ros_convert.h"

#include <cstring>

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/render/camera.h"
#include "engine/ros/ros_config.h"
#include "engine/ros/ros_io.h"
#include "engine/scene/scene.h"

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

TEST(RosConvert, GripperGoalsCarryFrankaGrippersFields) {
  GripperGoal grasp;
  grasp.kind = GripperGoal::Kind::kGrasp;
  grasp.width_m = 0.05;
  grasp.speed_mps = 0.1;
  grasp.epsilon_inner_m = 0.004;
  grasp.epsilon_outer_m = 0.006;
  grasp.force_n = 40.0;
  // franka_gripper's GraspGoal: width, epsilon {inner, outer}, speed, force
  const nlohmann::json j = nlohmann::json::parse(GripperGoalJson(grasp));
  EXPECT_EQ(j, nlohmann::json::parse(R"({"width": 0.05, "epsilon": {"inner": 0.004, "outer": 0.006}, "speed": 0.1, "force": 40.0})"));
  const GripperGoal back = GripperGoalFromJson(GripperGoal::Kind::kGrasp, j.dump());
  EXPECT_DOUBLE_EQ(back.epsilon_outer_m, 0.006);
  EXPECT_DOUBLE_EQ(back.force_n, 40.0);
  // the fingers close on the cube, at most to its inner tolerance
  EXPECT_NEAR(GripperTargetWidth(back), 0.046, 1e-12);
  // MoveGoal: width, speed only
  GripperGoal move;
  move.width_m = 0.08;
  move.speed_mps = 0.05;
  EXPECT_EQ(nlohmann::json::parse(GripperGoalJson(move)), nlohmann::json::parse(R"({"width": 0.08, "speed": 0.05})"));
  EXPECT_DOUBLE_EQ(GripperTargetWidth(GripperGoalFromJson(GripperGoal::Kind::kMove, GripperGoalJson(move))), 0.08);
  // a grasp needs its tolerances and force; errors name the field
  try {
    GripperGoalFromJson(GripperGoal::Kind::kGrasp, R"({"width": 0.05, "speed": 0.1, "force": 20})");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("epsilon"), std::string::npos) << e.what();
  }
  EXPECT_THROW(GripperGoalFromJson(GripperGoal::Kind::kMove, R"({"width": -0.01, "speed": 0.1})"), Error);
  EXPECT_THROW(GripperGoalFromJson(GripperGoal::Kind::kMove, "0.046"), Error);
  EXPECT_THROW(GripperGoalFromJson(GripperGoal::Kind::kMove, "{"), Error);
}

TEST(RosConvert, DepthPointsLieWhereTheCameraSawThem) {
  const render::Camera c = render::Camera::Perspective(8, 6, 60.0 * M_PI / 180.0, 0.1, 2.0, Eigen::Isometry3d::Identity());
  const InfoMsg info = InfoFromCamera(c, "cam");
  DepthMsg d;
  d.frame_id = "cam";
  d.stamp_s = 12.5;
  d.depth = cv::Mat(6, 8, CV_16U, cv::Scalar(500));
  d.depth.at<std::uint16_t>(2, 4) = 0;  // a hole
  d.depth.at<std::uint16_t>(4, 6) = 750;
  const PointsMsg all = PointsFromDepth(d, info, 1);
  EXPECT_EQ(all.frame_id, "cam");
  EXPECT_EQ(all.stamp_s, 12.5);
  ASSERT_EQ(all.xyz.size(), 3u * (48 - 1));
  // pixel (u 6, v 4) is point 4 * 8 + 6 less the hole before it
  const size_t k = 3 * (4 * 8 + 6 - 1);
  const Eigen::Vector3d p(all.xyz[k], all.xyz[k + 1], all.xyz[k + 2]);
  EXPECT_LT((p - c.BackProject(6, 4, 0.75)).norm(), 1e-6) << p.transpose();
  EXPECT_LT((c.Project(p) - Eigen::Vector2d(6, 4)).norm(), 1e-4);
  // every second pixel of every second row (12 of them, the hole and a nan among them); metres
  // work the same
  cv::Mat m;
  d.depth.convertTo(m, CV_32F, 0.001);
  m.at<float>(0, 0) = std::nanf("");
  d.depth = m;
  EXPECT_EQ(PointsFromDepth(d, info, 2).xyz.size(), 3u * (12 - 2));
  EXPECT_THROW(PointsFromDepth(d, InfoMsg{}, 1), Error);
}

TEST(RosConvert, MarkerBoardKeepsThePictureAndClearsANamespace) {
  MarkerBoard board;
  board.Apply(CubeMarkers({perception::CubePose{}, perception::CubePose{}}, 0.05));
  board.Apply({PushArrow({0.5, 0, 0.02}, {0.55, 0, 0.02}, 3)});
  std::vector<MarkerMsg> all = board.All();
  // one global delete-all first (rviz's DELETEALL ignores the namespace), then what is kept
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].kind, MarkerMsg::Kind::kDeleteAll);
  // new estimates replace the cubes only: the push stays
  board.Apply(CubeMarkers({perception::CubePose{}}, 0.05));
  all = board.All();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(std::count_if(all.begin(), all.end(), [](const MarkerMsg& m) { return m.ns == "push"; }), 1);
  EXPECT_EQ(std::count_if(all.begin(), all.end(), [](const MarkerMsg& m) { return m.ns == "cubes"; }), 1);
  // a proposed push on the grid, at the push height
  const push::PushGrid grid;
  const MarkerMsg p = ProposedPushArrow(grid, push::PushAction{0, 0, 20, 30}, 0.025, false, 0);
  ASSERT_EQ(p.points_W.size(), 2u);
  EXPECT_LT((p.points_W[1] - Eigen::Vector3d(0.60, 0.15, 0.025)).norm(), 1e-12);
  EXPECT_GT(p.r, p.g);  // invalid: red
  // the true scene: four walls, the plate, each cube, as they lie
  scene::Scene s;
  s.walls = scene::MakeWalls(s.bin);
  s.plate = scene::MakeDefaultPlate();
  s.blocks.resize(2);
  s.blocks[1].q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const std::vector<MarkerMsg> truth = SceneMarkers(s);
  ASSERT_EQ(truth.size(), 7u);
  EXPECT_TRUE(truth.back().q_W.isApprox(s.blocks[1].q_WB));
}

TEST(RosConvert, RobotDescriptionMakesMeshPathsAbsolute) {
  const std::string urdf =
      R"(<robot name="r"><link name="a"><visual><geometry><mesh filename="meshes/a.dae"/></geometry></visual>)"
      R"(<visual><geometry><mesh filename="package://p/b.stl"/></geometry></visual>)"
      R"(<visual><geometry><mesh filename="/abs/c.stl"/></geometry></visual></link></robot>)";
  const std::string out = RobotDescription(urdf, "/x/robots/r");
  EXPECT_NE(out.find(R"(filename="file:///x/robots/r/meshes/a.dae")"), std::string::npos) << out;
  EXPECT_NE(out.find(R"(filename="package://p/b.stl")"), std::string::npos) << out;
  EXPECT_NE(out.find(R"(filename="file:///abs/c.stl")"), std::string::npos) << out;
  // the panda's urdf has primitives only: published as it is
  const std::string panda = ReadTextFile(DefaultUrdfPath());
  EXPECT_EQ(RobotDescription(panda, DefaultUrdfPath().parent_path()), panda);
}

TEST(RosConfig, DefaultLoadsAndErrorsNameTheField) {
  const RosConfig c = DefaultRosConfig();
  // the command topic of franka_ros' position_joint_trajectory_controller (a ros_control
  // joint_trajectory_controller), joint names panda_joint1..7
  EXPECT_EQ(c.topics.trajectory, "/position_joint_trajectory_controller/command");
  const robot::RobotModel model = robot::RobotModel::LoadDefault();
  const std::vector<std::string> names = ArmJointNames(model);
  ASSERT_EQ(names.size(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(names[i], "panda_joint" + std::to_string(i + 1));
  EXPECT_EQ(c.topics.gripper_move, "/pushtamp/gripper/move");
  EXPECT_EQ(c.topics.gripper_grasp, "/pushtamp/gripper/grasp");
  EXPECT_EQ(c.topics.points, "/camera/depth/points");
  EXPECT_EQ(c.sim.robot_description, "/robot_description");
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
