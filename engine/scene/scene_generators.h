#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/scene/scene.h"

namespace pushtamp::scene {

// settings for making scenes; assets/config/scene_defaults.json holds the defaults
struct GeneratorConfig {
  BinSpec bin;
  double block_edge_m = 0.05;
  double block_mass_kg = 1.0;
  double block_friction = 1.0;
  Box plate;
  RobotStart robot;
  Eigen::Vector2d centre_region_m{0.18, 0.26};  // block footprints stay inside, centred on the bin
  double uniform_min_gap_m = 0.001;
  double interlock_pitch_m = 0.06;
  double interlock_centre_jitter_m = 0.01;
  double interlock_others_min_gap_m = 0.01;
  int max_attempts = 200;  // whole-scene restarts before giving up
};

GeneratorConfig LoadGeneratorConfig(const std::filesystem::path& path);
// assets/config/scene_defaults.json
GeneratorConfig DefaultGeneratorConfig();

// a scene with no blocks: walls at their nominal poses, plate, robot start
Scene EmptyScene(const GeneratorConfig& config);

// random non-overlapping cubes (random yaw) in the bin's centre region
Scene GenerateUniform(int num_blocks, std::uint64_t seed, const GeneratorConfig& config);

// four cubes on a 2 x 2 lattice at a random yaw near the bin centre, the rest elsewhere
Scene GenerateInterlock(int num_blocks, std::uint64_t seed, const GeneratorConfig& config);

// by name ("uniform" or "interlock"); throws pushtamp::Error for an unknown name
Scene Generate(const std::string& generator, int num_blocks, std::uint64_t seed, const GeneratorConfig& config);

// true if two boxes' footprints come closer than gap_m (separating-axis test on the rectangles)
bool FootprintsOverlap(const Box& a, const Box& b, double gap_m);

}  // namespace pushtamp::scene
