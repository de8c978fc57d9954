#pragma once

// what the tamp tests share: the default solver, cubes and scenes by hand (tamp_tests); for the
// grasp tests, the streams of a scene and one of the sampled top grasps picked by its turn, offset
// and face (grasp_testing)
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/motion/motion_config.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene_generators.h"
#include "engine/tamp/bin_picking.h"
#include "engine/tamp/grasp_sweep.h"
#include "engine/tamp/solver.h"

namespace pushtamp::tamp::tamp_tests {

inline const Solver& TheSolver() {
  static const Solver s;
  return s;
}

inline scene::Box Cube(int i, double x, double y, double yaw = 0.0) {
  const auto cfg = scene::DefaultGeneratorConfig();
  scene::Box b;
  b.name = "block_" + std::to_string(i);
  b.size_m = Eigen::Vector3d::Constant(cfg.block_edge_m);
  b.mass_kg = cfg.block_mass_kg;
  b.friction = cfg.block_friction;
  b.p_WB = Eigen::Vector3d(x, y, cfg.block_edge_m / 2.0);
  b.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return b;
}

inline scene::Scene SceneWith(const std::vector<scene::Box>& blocks) {
  scene::Scene s = scene::EmptyScene(scene::DefaultGeneratorConfig());
  s.blocks = blocks;
  return s;
}

}  // namespace pushtamp::tamp::tamp_tests

namespace pushtamp::tamp::grasp_testing {

inline const robot::RobotModel& GraspTestRobot() {
  static const robot::RobotModel model = robot::RobotModel::LoadDefault();
  return model;
}

// block_i at (x, y) on the floor, turned by yaw_rad; a scene of such cubes
inline scene::Box GraspTestCube(int i, double x, double y, double yaw_rad = 0.0) {
  return tamp_tests::Cube(i, x, y, yaw_rad);
}
inline scene::Scene GraspTestScene(const std::vector<scene::Box>& blocks) { return tamp_tests::SceneWith(blocks); }

inline std::unique_ptr<BinPickingStreams> GraspTestStreams(const scene::Scene& s, const TampConfig& config) {
  return std::make_unique<BinPickingStreams>(GraspTestRobot(), s, config, motion::DefaultMotionConfig());
}

// a grasp's offset along the face: the tool's origin along its x axis in the cube frame
inline double GraspOffsetM(const Eigen::Isometry3d& X_TB) {
  const Eigen::Isometry3d X_BT = X_TB.inverse();
  return X_BT.translation().dot(X_BT.linear().col(0));
}

// its hand turn k (0..3): the tool's x axis along the cube's x (0), y (1), -x (2) or -y (3)
inline int GraspHandTurn(const Eigen::Isometry3d& X_TB) {
  const Eigen::Vector3d x_B = X_TB.inverse().linear().col(0);
  const double k = (std::atan2(x_B.y(), x_B.x()) - GraspTurnRad(X_TB)) / (M_PI / 2.0);
  return ((static_cast<int>(std::lround(k)) % 4) + 4) % 4;
}

inline bool IsGrasp(const Eigen::Isometry3d& X_TB, int k, double turn_rad, double offset_m) {
  return GraspHandTurn(X_TB) == k && std::abs(GraspTurnRad(X_TB) - turn_rad) < 1e-9 &&
         std::abs(GraspOffsetM(X_TB) - offset_m) < 1e-9;
}

// the sampled top grasp (BinPickingStreams::TopGrasps) with that hand turn, turn and offset
inline std::optional<Eigen::Isometry3d> FindTopGrasp(const BinPickingStreams& streams, int k, double turn_rad,
                                                     double offset_m) {
  for (const Eigen::Isometry3d& X_TB : streams.TopGrasps()) {
    if (IsGrasp(X_TB, k, turn_rad, offset_m)) return X_TB;
  }
  return std::nullopt;
}

}  // namespace pushtamp::tamp::grasp_testing
