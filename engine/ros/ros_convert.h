#pragma once

// the ros side's plain messages (ros_io.h) <-> the engine's types: cameras, joint trajectories
// (arm joints only: the gripper has its own command) and rviz markers
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "engine/motion/trajectory.h"
#include "engine/perception/cube_estimator.h"
#include "engine/push/push_config.h"
#include "engine/render/camera.h"
#include "engine/robot/robot_model.h"
#include "engine/ros/ros_io.h"
#include "engine/scene/scene.h"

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

// rviz: the estimated cubes (replacing the last ones), the push sent to the robot, a push the
// planner proposed and simulated (green valid, red not), a tool path
std::vector<MarkerMsg> CubeMarkers(const std::vector<perception::CubePose>& cubes, double edge_m);
MarkerMsg PushArrow(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W, int id);
MarkerMsg ProposedPushArrow(const push::PushGrid& grid, const push::PushAction& action, double height_m, bool valid, int id);
MarkerMsg ToolPath(const robot::RobotModel& model, const std::vector<Eigen::VectorXd>& path, int id);
// the sim's true scene: walls, plate and cubes as they are in bullet
std::vector<MarkerMsg> SceneMarkers(const scene::Scene& scene);

// the markers rviz should show now, by namespace and id: a delete-all of a namespace clears it;
// All() is one global delete-all and then every marker kept, so a latched message alone shows
// the whole picture to a late subscriber
class MarkerBoard {
 public:
  void Apply(const std::vector<MarkerMsg>& markers);
  std::vector<MarkerMsg> All() const;

 private:
  std::map<std::pair<std::string, int>, MarkerMsg> markers_;
};

// robot_description for rviz and robot_state_publisher: the urdf's text with every relative mesh
// filename made an absolute file:// uri under urdf_dir (package:// and file:// uris are kept)
std::string RobotDescription(const std::string& urdf_text, const std::filesystem::path& urdf_dir);
// assets/config/robot.json's urdf
std::filesystem::path DefaultUrdfPath();

// a depth image (CV_16U millimetres or CV_32F metres) as points in its optical frame through
// camera_info's K: every stride-th pixel of every stride-th row, holes (0, nan) left out
PointsMsg PointsFromDepth(const DepthMsg& depth, const InfoMsg& info, int stride);

}  // namespace pushtamp::ros_bridge
