#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/robot/kinematic_tree.h"

namespace pushtamp::robot {

// a kinematic tree plus the roles of its parts: the arm chain from base to tool and the gripper
struct RobotModel {
  KinematicTree tree;
  std::string base_link, tool_link;
  int base = 0, tool = 0;       // link indices
  std::vector<int> arm;         // position indices of the arm chain, base to tool
  int finger = -1;              // position index of the (mimicked) finger joint, -1 if none

  // full position vector from arm positions and a finger opening
  Eigen::VectorXd FullPositions(const Eigen::VectorXd& q_arm, double finger_m) const;
  Eigen::VectorXd ArmPositions(const Eigen::VectorXd& q_full) const;
  Eigen::Isometry3d ToolPose(const Eigen::VectorXd& q_full) const;

  // from a robot config json (assets/config/robot.json format); errors name file and field
  static RobotModel Load(const std::filesystem::path& config_path);
  // assets/config/robot.json: the panda
  static RobotModel LoadDefault();
};

}  // namespace pushtamp::robot
