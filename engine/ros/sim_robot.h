#pragma once

// pushtamp-ros-sim: a simulated panda and depth camera behind the real robot's topics. bullet
// runs the scene; joint trajectories received on the controller's command topic are followed in
// dynamics (the robot pushes what it meets), the gripper topic closes on (holds) or opens (lets
// go of) the cube between the fingers; the bin camera's 640 x 480 depth is rendered with the
// sensor noise model and published with camera_info, joint states at their rate, and a report of
// where the cubes are. faults for tests come on a topic: "drop_depth S", "drop_camera_info S",
// "pause_joint_states S", "late_depth S AGE" (S seconds of wall clock), several separated by ';',
// each optionally "at DELAY ..." (seconds from now) or "after_trajectory N ..." (when the N-th
// trajectory arrives).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/execute/physical_arm.h"
#include "engine/motion/trajectory.h"
#include "engine/perception/depth_image.h"
#include "engine/perception/observer.h"
#include "engine/robot/robot_model.h"
#include "engine/ros/ros_config.h"
#include "engine/ros/ros_io.h"
#include "engine/scene/scene.h"

namespace pushtamp::render {
class EglContext;
}
namespace pushtamp::sim {
class World;
}

namespace pushtamp::ros_bridge {

// the scene of a sim config: "demo" is assets/config/demo.json's, settled; else a scene file
scene::Scene SimScene(const std::string& which, const robot::RobotModel& model);

class SimRobot {
 public:
  SimRobot(const RosConfig& config, const scene::Scene& scene, std::filesystem::path report_path);
  ~SimRobot();
  void Spin();

 private:
  void OnTrajectory(const TrajectoryMsg& msg);
  void OnGripper(const GripperGoal& goal);
  void OnFault(const std::string& faults);
  void Step();  // one physics step: the trajectory, the gripper, held cubes
  void PublishJoints();
  void PublishDepth();
  void Report();

  RosConfig config_;
  robot::RobotModel model_;
  scene::Scene scene_;
  // the panda in physics (engine/execute): the trajectories drive its motors, the gripper command
  // its hand; a cube is held by the pads' friction alone
  std::unique_ptr<execute::PhysicalArm> arm_;
  Eigen::VectorXd q_cmd_prev_;  // the last commanded configuration (for the velocity feed-forward)
  std::unique_ptr<render::EglContext> context_;
  std::unique_ptr<perception::Observer> observer_;
  perception::DepthNoiseConfig noise_;
  std::filesystem::path report_path_;
  std::string last_report_;

  Eigen::VectorXd q_;  // full positions, measured
  double finger_m_ = 0.0, finger_target_m_ = 0.0;
  std::optional<std::string> held_;  // the cube between the closed pads and off its support, if any
  void FindHeld();
  // what went wrong on the sim's side (a trajectory refused): the report's succeeded needs every
  // cube on the plate and none of these
  std::vector<std::string> problems_;
  std::optional<motion::JointTrajectory> active_;
  double active_t_s_ = 0.0;
  int trajectories_ = 0, depth_frames_ = 0;

  // fault windows, wall clock
  double drop_depth_from_ = 0, drop_depth_until_ = 0, drop_info_from_ = 0, drop_info_until_ = 0;
  double pause_joints_from_ = 0, pause_joints_until_ = 0, late_from_ = 0, late_until_ = 0;
  double late_by_s_ = 0.0;
  std::vector<std::pair<int, std::string>> pending_faults_;  // (trajectory number, fault)
  std::unique_ptr<RosIo> io_;
};

}  // namespace pushtamp::ros_bridge
