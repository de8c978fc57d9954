#pragma once

// what a scene's cubes do to each other as physics sees them: touching pairs, tilted cubes,
// cubes resting on others or leaning on a wall, and each cube's nearest gap to another
#include <vector>

#include "engine/scene/scene.h"

namespace pushtamp::sim {

struct CensusTolerances {
  double touch_m = 0.0005;     // bodies closer than this touch (bullet's contact points)
  double tilt_rad = 0.02;      // a cube whose most upright face is turned more is tilted
  double off_floor_m = 0.001;  // a cube whose lowest corner is higher is off the floor
};

// the census of the scene's blocks (uprighted and settled are left at their defaults)
scene::PhysicsLeft Census(const scene::Scene& scene, const CensusTolerances& tolerances = {});

// the angle between world z and the block axis nearest it (0 for a cube lying on a face)
double TiltFromFlat_rad(const scene::Box& block);

// the same block with its axes renamed so its z is the axis nearest world up (a cube's 24
// symmetric frames are one pose; boxes of unequal sides are returned unchanged)
scene::Box CanonicalCubeFrame(const scene::Box& block);

// per block, the distance from its footprint to the nearest other block's footprint on the floor
// plane (0 when they overlap or touch), the nearest face-to-face gap of cubes lying flat; for a
// tilted or stacked cube it is the footprints' (its body's z = 0 section) gap. infinity with
// fewer than two blocks
std::vector<double> NearestGaps_m(const scene::Scene& scene);

}  // namespace pushtamp::sim
