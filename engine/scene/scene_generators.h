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
  // "cluster": the cubes side by side on a square lattice, a connected shape grown at random
  struct Cluster {
    double gap_min_m = 0.001;          // the lattice pitch is the edge plus a gap drawn in [min, max]
    double gap_max_m = 0.004;
    double centre_jitter_m = 0.01;     // the shape's centre, around the bin centre
    double yaw_jitter_rad = 0.03;      // each cube turned this much at most from the lattice (and at most gap / edge)
  } cluster;
  // "dropped" (engine/sim/dropped_scene.h): cubes released over a centred square and settled
  struct Drop {
    double square_m = 0.10;            // side of the square the cube centres are drawn in
    double release_gap_m = 0.005;      // a cube starts this far above the highest cube under it
    double fall_s = 0.5;               // physics after each release (the authors' 0.5 s)
    double rest_max_s = 3.0;           // then until every body is at rest, at most this long
    int tries_per_cube = 50;           // releases of one cube before the whole scene starts again
    double flat_tolerance_m = 0.002;   // a kept cube's centre is this close to edge / 2 above the floor
    double tilt_tolerance_rad = 0.02;  // and a face this close to flat on the floor
    double wall_tolerance_m = 0.002;   // and no wall moved farther
  } drop;
  // "authors" (engine/sim/authors_scene.h): the authors' fig. 9 procedure, every cube spawned at
  // once (overlapping), a short fall, no redraws (../shared/reference/pusher.md)
  struct Authors {
    double square_m = 0.10;            // side of the centred square the cube centres are drawn in
    double spawn_above_rest_m = 0.005; // spawn height of a centre above its resting height (their z = 0.03)
    double fall_s = 0.5;               // their physics after the spawn
    double gravity_mps2 = 10.0;        // their gravity
    int fall_solver_iterations = 50;   // pybullet's default
    // ours (docs/foundation.md): bullet's default 0.04 m lets the contact solver fling cubes
    // spawned inside each other out of the bin; 0 pushes every overlap apart without velocity
    double fall_split_impulse_depth_m = 0.0;
    double upright_tilt_rad = 0.5;     // then a cube tilted this much or more is set upright where it lies
    // ours: then physics until every body rests (at most this long; 0: the scene as the fall left it)
    double settle_max_s = 3.0;
    // settles again in a fresh world from the poses read back, until one moves no cube more than
    // restart_tolerance_m (at most this many; 0: none)
    int restart_settles = 3;
    double restart_tolerance_m = 0.0005;
  } authors;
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

// n cubes packed side by side: a connected shape of n cells of a square lattice (each new cell a
// uniformly drawn free neighbour of the shape) with millimetre gaps, at a random yaw near the bin
// centre (config.cluster); footprints stay inside the centre region and apart
Scene GenerateCluster(int num_blocks, std::uint64_t seed, const GeneratorConfig& config);

// a cube for the "dropped" generator (engine/sim/dropped_scene.h settles it): block_<index> at
// a uniform random centre in the centred square of side config.drop.square_m, uniform yaw,
// released config.drop.release_gap_m above the highest cube of `s` whose footprint it shares.
// each (seed, index, try_index) draws its own pose.
Box DropCandidate(const Scene& s, int index, std::uint64_t seed, int try_index, const GeneratorConfig& config);

// a cube for the "authors" generator (engine/sim/authors_scene.h): block_<index> at a uniform
// random centre in the centred square of side config.authors.square_m, uniform yaw in [-pi, pi],
// config.authors.spawn_above_rest_m above its resting height, with no regard for the others
Box AuthorsSpawn(int index, std::uint64_t seed, const GeneratorConfig& config);

// by name ("uniform", "interlock" or "cluster"; "dropped" and "authors" need physics: sim::GenerateScene); throws pushtamp::Error for an unknown name
Scene Generate(const std::string& generator, int num_blocks, std::uint64_t seed, const GeneratorConfig& config);

// true if two boxes' footprints come closer than gap_m (separating-axis test on the rectangles)
bool FootprintsOverlap(const Box& a, const Box& b, double gap_m);
// the distance between two boxes' footprints (0 when they overlap or touch)
double FootprintGap_m(const Box& a, const Box& b);
// how deep two boxes' footprints overlap: the shortest move along an edge normal that parts them
// (0 when they are apart or touch)
double FootprintPenetration_m(const Box& a, const Box& b);

}  // namespace pushtamp::scene
