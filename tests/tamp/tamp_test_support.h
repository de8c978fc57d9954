#pragma once

// what the tamp tests share: the default solver, a cube, a scene with given cubes
#include <string>
#include <vector>

#include "engine/scene/scene_generators.h"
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
