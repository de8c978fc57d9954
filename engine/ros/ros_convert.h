#pragma once

// the ros side's plain messages (ros_io.h) <-> the engine's types: cameras, joint trajectories
// (arm joints only: the gripper has its own command) and rviz markers
#include <string>
#include <vector>

#include "engine/motion/trajectory.h"
#include "engine/perception/cube_estimator.h"
#include "engine/render/camera.h"
#include "engine/robot/robot_model.h"
#include "engine/ros/ros_io.h"

namespace pushtamp::ros_bridge {

// a pinhole camera from camera_info (K, size) at X_WC; throws for a camera_info with no K or size
render::Camera CameraFromInfo(const InfoMsg& info, const Eigen::Isometry3d& X_WC, double near_m, double far_m);
InfoMsg InfoFromCamera(const render::Camera& camera, const std::string& frame_id);

// the names of the arm's joints (the model's arm positions, in order)
std::vector<std::string> ArmJointNames(const robot::RobotModel& model);
// the arm positions of joint_states by name; false when one is missing
bool ArmFromJoints(const robot::RobotModel& model, const JointsMsg& joints, Eigen::VectorXd* q_arm);
// a joint path (full positions) timed at the model's velocity limits times velocity_scale
TrajectoryMsg TrajectoryFromPath(const robot::RobotModel& model, const std::vector<Eigen::VectorXd>& path, double velocity_scale);
TrajectoryMsg TrajectoryFromTimed(const robot::RobotModel& model, const motion::JointTrajectory& trajectory);
// full positions of a trajectory message (the finger at finger_m); throws when an arm joint is
// missing, a point has the wrong size or time goes back
motion::JointTrajectory TimedFromTrajectory(const robot::RobotModel& model, const TrajectoryMsg& msg, double finger_m);

// rviz: the estimated cubes (replacing the last ones), the chosen push, a tool path
std::vector<MarkerMsg> CubeMarkers(const std::vector<perception::CubePose>& cubes, double edge_m);
MarkerMsg PushArrow(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, int id);
MarkerMsg ToolPath(const robot::RobotModel& model, const std::vector<Eigen::VectorXd>& path, int id);

}  // namespace pushtamp::ros_bridge
