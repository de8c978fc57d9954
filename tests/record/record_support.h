#pragma once

// a small teleoperation session the record tests share: one or two cubes, jogs, a grasp, a lift,
// a release
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "engine/common/error.h"

#include "engine/record/action.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/scene_json.h"
#include "tests/support/test_support.h"

namespace pushtamp::record::testing {

// what the pushtamp::Error f throws says, or "" when it throws none
using pushtamp::testing_support::ErrorOf;

inline const robot::RobotModel& Model() {
  static const robot::RobotModel model = robot::RobotModel::LoadDefault();
  return model;
}

// the empty bin with cubes at the given (x, y), yaw 0
inline scene::Scene Cubes(const std::vector<Eigen::Vector2d>& xy) {
  const scene::GeneratorConfig config = scene::DefaultGeneratorConfig();
  scene::Scene s = scene::EmptyScene(config);
  for (size_t i = 0; i < xy.size(); ++i) {
    scene::Box b;
    b.name = "block_" + std::to_string(i);
    b.size_m = Eigen::Vector3d::Constant(config.block_edge_m);
    b.mass_kg = config.block_mass_kg;
    b.friction = config.block_friction;
    b.p_WB = Eigen::Vector3d(xy[i].x(), xy[i].y(), config.block_edge_m / 2.0);
    s.blocks.push_back(b);
  }
  scene::Validate(s, "test scene");
  return s;
}

// the arm positions of a top-down tool pose over (x, y) at height z
inline Eigen::VectorXd TopDownArm(const Eigen::VectorXd& q_seed, double x, double y, double z) {
  robot::InverseKinematics ik(Model().tree, Model().base_link, Model().tool_link);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  robot::IkOptions o;
  o.seed = 1;
  const robot::IkResult r = ik.Solve(X, q_seed, o);
  EXPECT_TRUE(r.success);
  return Model().ArmPositions(r.q);
}

// open, over the cube at (0.5, 0), down, grasp, lift, carry, jog joints, set down, release
// q_start: the full configuration the session starts from
inline std::vector<nlohmann::json> PickSession(const Eigen::VectorXd& q_start) {
  std::vector<nlohmann::json> a;
  a.push_back(GripperAction(0.04));
  a.push_back(MoveArmAction(TopDownArm(q_start, 0.5, 0.0, 0.10)));
  for (int k = 0; k < 3; ++k) a.push_back(JogToolAction(Eigen::Vector3d(0, 0, -0.025), 0.0));
  a.push_back(GraspAction());
  for (int k = 0; k < 3; ++k) a.push_back(JogToolAction(Eigen::Vector3d(0, 0.01, 0.02), 0.05));
  a.push_back(JogJointAction(6, -0.2));
  a.push_back(JogJointAction(0, 0.05));
  for (int k = 0; k < 2; ++k) a.push_back(JogToolAction(Eigen::Vector3d(0, 0, -0.028), 0.0));
  a.push_back(ReleaseAction());
  a.push_back(JogToolAction(Eigen::Vector3d(0, 0, 0.05), 0.0));
  a.push_back(WaitAction(24));
  return a;
}

}  // namespace pushtamp::record::testing
