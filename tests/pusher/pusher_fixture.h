#pragma once

// hand-made scenes and small datasets and configs for the pusher tests
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/scene/scene_generators.h"
#include "engine/scene/scene_json.h"
#include "tests/support/test_support.h"
#include "tests/support/tiny_pusher_config.h"

namespace pushtamp::pusher::testing {

// four blocks on a 2 x 2 lattice of 0.06 pitch (1 cm gaps) at the bin centre, axis aligned:
// no top grasp fits between them, so the solver cannot solve it
inline scene::Scene Interlock2x2(double yaw_rad = 0.0) {
  const scene::GeneratorConfig c = scene::DefaultGeneratorConfig();
  scene::Scene s = scene::EmptyScene(c);
  const Eigen::Vector2d centre = c.bin.center_xy_m;
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw_rad).toRotationMatrix();
  const Eigen::Vector2d offsets[4] = {{-0.03, -0.03}, {0.03, -0.03}, {0.03, 0.03}, {-0.03, 0.03}};
  for (int i = 0; i < 4; ++i) {
    scene::Box b;
    b.name = "block_" + std::to_string(i);
    b.size_m = Eigen::Vector3d::Constant(c.block_edge_m);
    b.mass_kg = c.block_mass_kg;
    b.friction = c.block_friction;
    const Eigen::Vector2d p = centre + R * offsets[i];
    b.p_WB = {p.x(), p.y(), c.block_edge_m / 2};
    b.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
    s.blocks.push_back(b);
  }
  return s;
}

// one block at (x, y), axis aligned
inline scene::Scene OneBlock(double x_m, double y_m) {
  const scene::GeneratorConfig c = scene::DefaultGeneratorConfig();
  scene::Scene s = scene::EmptyScene(c);
  scene::Box b;
  b.name = "block_0";
  b.size_m = Eigen::Vector3d::Constant(c.block_edge_m);
  b.mass_kg = c.block_mass_kg;
  b.friction = c.block_friction;
  b.p_WB = {x_m, y_m, c.block_edge_m / 2};
  s.blocks.push_back(b);
  return s;
}

// a dataset file of these scenes (as pushtamp dataset writes it)
inline std::filesystem::path WriteDataset(const std::filesystem::path& path, const std::vector<scene::Scene>& scenes,
                                          const std::string& generator = "hand") {
  std::ofstream out(path);
  for (size_t i = 0; i < scenes.size(); ++i) {
    out << nlohmann::json{{"seed", i}, {"generator", generator}, {"blocks", scenes[i].blocks.size()},
                          {"status", "FAILED"}, {"scene", scene::ToJson(scenes[i])}}
               .dump()
        << "\n";
  }
  return path;
}

// a small training config over these datasets: a narrow cnn, short rollouts, two updates
inline nlohmann::json TinyTrainConfig(const std::vector<std::string>& datasets, int num_envs = 2, int num_steps = 5) {
  return testing_support::TinyPusherTrainConfig(datasets, num_envs, num_steps, 2 * num_envs * num_steps);
}

}  // namespace pushtamp::pusher::testing
