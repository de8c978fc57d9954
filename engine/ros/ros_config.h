#pragma once

// assets/config/ros.json: topics, frames and limits of the bridge (pushtamp-ros) and the
// simulated robot and camera (pushtamp-ros-sim)
#include <filesystem>
#include <string>

namespace pushtamp::ros_bridge {

struct RosTopics {
  std::string depth, camera_info, joint_states;
  // a joint_trajectory_controller's command topic (trajectory_msgs/JointTrajectory)
  std::string trajectory;
  // franka_gripper's two actions' goals, field for field (json in std_msgs/String; docs/ros.md)
  std::string gripper_move, gripper_grasp;
  std::string request, status, markers;
  // the sim's: its depth camera's point cloud (sensor_msgs/PointCloud2), its true scene (markers)
  std::string points, sim_scene, sim_report, sim_fault;
};

struct RosFrames {
  std::string world = "world";
  std::string camera = "camera_depth_optical_frame";
  bool camera_pose_from_tf = true;  // false: the camera pose of assets/config/camera.json
};

struct BridgeConfig {
  double max_depth_age_s = 1.0;         // a depth image older than this (by its stamp) is stale
  double max_camera_info_age_s = 5.0;   // no camera_info for this long: missing
  double max_joint_states_age_s = 0.25; // no joint_states for this long: a gap
  double settle_after_motion_s = 0.3;   // a depth image must be stamped this long after the motion ended
  double wait_for_data_s = 3.0;         // one wait for fresh data ...
  int retries = 5;                      // ... and this many more before the request fails
  double goal_tolerance_rad = 0.01;     // a motion is done when every arm joint is this close to its end
  double start_tolerance_rad = 0.02;    // a trajectory is sent only if the arm is this close to its start
  double motion_timeout_factor = 3.0;   // a motion fails after factor * duration + extra
  double motion_timeout_extra_s = 10.0;
  // a grasp (franka_gripper's grasp goal): the cube's edge as the width, held when the fingers
  // stop within [width - inner, width + outer]; both gripper goals at this speed (m/s of the width)
  double grasp_epsilon_inner_m = 0.004;
  double grasp_epsilon_outer_m = 0.004;
  double grasp_force_n = 70.0;
  double gripper_speed_mps = 0.1;
  double gripper_wait_s = 0.6;
  std::string pusher = "learned";
  unsigned long long seed = 0;
  int max_pushes = 10;
  double budget_s = 60.0;
};

struct SimConfig {
  std::string scene = "demo";           // "demo" (assets/config/demo.json's scene) or a scene json path
  double depth_rate_hz = 3.0;
  double joint_states_rate_hz = 50.0;
  double time_scale = 4.0;              // simulated seconds per wall-clock second
  std::string noise = "config/depth_noise.json";  // under assets/, or a path
  unsigned long long noise_seed = 1;
  double attach_distance_m = 0.04;      // the report's held cube: its centre this close to the tool, the pads closed on it
  std::string robot_description = "/robot_description";  // the parameter the urdf is put in (rviz, robot_state_publisher); empty: none
  int points_stride = 2;                // the point cloud takes every n-th pixel of every n-th row
};

struct RosConfig {
  RosTopics topics;
  RosFrames frames;
  BridgeConfig bridge;
  SimConfig sim;
};

// errors name the file and the field
RosConfig LoadRosConfig(const std::filesystem::path& path);
RosConfig DefaultRosConfig();  // assets/config/ros.json

}  // namespace pushtamp::ros_bridge
