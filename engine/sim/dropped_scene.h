#pragma once

#include <cstdint>
#include <string>

#include "engine/scene/scene_generators.h"

namespace pushtamp::sim {

// how a dropped scene was reached: releases made and why the refused ones were refused
struct DropReport {
  int attempts = 0;            // whole scenes started, the kept one included
  int releases = 0;            // cubes released, the kept ones included
  int refused_off_floor = 0;   // the cube came to rest on another or tilted, or did not come to rest
  int refused_out_of_bin = 0;  // a cube left the bin's inner rectangle
  int refused_wall_moved = 0;  // a wall was shoved farther than the tolerance
};

// dense scenes made as the authors' evaluation made its scenes, by dropping: one cube after the
// other is released at a uniform random centre and yaw in a square at the bin centre
// (config.drop), just above the cubes under it, and physics runs config.drop.fall_s and then until
// everything rests. a release is kept when every cube then lies flat on the floor inside the bin
// and no wall moved; otherwise that cube is released again elsewhere, and after
// config.drop.tries_per_cube refused releases the scene starts again. the cubes are finally
// snapped exactly flat (they were within the tolerances); the walls keep the poses the physics
// left them in (within config.drop.wall_tolerance_m of nominal). the same seed and config give the
// same scene. throws after max_attempts scenes.
scene::Scene GenerateDropped(int num_blocks, std::uint64_t seed, const scene::GeneratorConfig& config,
                             DropReport* report = nullptr);

// every generator by name: "uniform", "interlock" and "cluster" (engine/scene), "dropped" (above),
// "authors" (engine/sim/authors_scene.h)
scene::Scene GenerateScene(const std::string& generator, int num_blocks, std::uint64_t seed,
                           const scene::GeneratorConfig& config);

}  // namespace pushtamp::sim
