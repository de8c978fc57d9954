#include "engine/sim/authors_scene.h"

#include <algorithm>
#include <cmath>

#include "engine/common/error.h"
#include "engine/common/rotation.h"
#include "engine/sim/scene_census.h"
#include "engine/sim/world.h"

namespace pushtamp::sim {

scene::Scene GenerateAuthors(int num_blocks, std::uint64_t seed, const scene::GeneratorConfig& c) {
  if (num_blocks < 0 || num_blocks > 16) {
    throw Error("authors generator: --blocks must be in [0, 16], got " + std::to_string(num_blocks));
  }
  scene::Scene s = scene::EmptyScene(c);
  s.provenance = {"authors", seed, std::nullopt};
  for (int i = 0; i < num_blocks; ++i) s.blocks.push_back(scene::AuthorsSpawn(i, seed, c));

  // their fall: overlapping cubes pushed apart by the contact solver
  {
    WorldOptions o;
    o.gravity_mps2 = c.authors.gravity_mps2;
    o.solver_iterations = c.authors.fall_solver_iterations;
    o.split_impulse_depth_m = c.authors.fall_split_impulse_depth_m;
    World world(s, nullptr, o);
    world.Step(static_cast<int>(std::lround(c.authors.fall_s / o.time_step_s)));
    world.ReadBack(s);
  }

  // their upright rule, where the cube lies (its centre on the floor, the same yaw)
  scene::PhysicsLeft left;
  for (scene::Box& b : s.blocks) {
    b = CanonicalCubeFrame(b);
    if (TiltFromFlat_rad(b) < c.authors.upright_tilt_rad) continue;
    const Eigen::Vector3d side = b.q_WB.toRotationMatrix().col(0);
    b.set_X_WB(PoseFromXyzYaw({b.p_WB.x(), b.p_WB.y(), b.size_m.z() / 2.0}, std::atan2(side.y(), side.x())));
    left.uprighted.push_back(b.name);
  }

  // ours: to rest
  if (c.authors.settle_max_s > 0) {
    World world(s, nullptr);
    left.settled = world.Settle(c.authors.settle_max_s).settled;
    world.ReadBack(s);
    for (scene::Box& b : s.blocks) b = CanonicalCubeFrame(b);
    // a restart: a fresh world from the poses read back (what every later user of the scene builds)
    // holds what a settled world held only if nothing in it leans on contact history; settled again
    // until a restart moves nothing
    for (int round = 0; round < c.authors.restart_settles; ++round) {
      scene::Scene after = s;
      World fresh(s, nullptr);
      const bool settled = fresh.Settle(c.authors.settle_max_s).settled;
      fresh.ReadBack(after);
      double moved_m = 0.0;
      for (size_t i = 0; i < after.blocks.size(); ++i) {
        after.blocks[i] = CanonicalCubeFrame(after.blocks[i]);
        moved_m = std::max(moved_m, (after.blocks[i].p_WB - s.blocks[i].p_WB).norm());
      }
      // a scene a restart leaves in place is kept as it was (the restart's own sub-millimetre drop is not taken)
      if (moved_m < c.authors.restart_tolerance_m) break;
      s = std::move(after);
      left.settled = settled;
      ++left.restarts;
    }
  }

  const scene::PhysicsLeft census = Census(s);
  left.touching = census.touching;
  left.tilted = census.tilted;
  left.resting_on = census.resting_on;
  left.leaning_on_wall = census.leaning_on_wall;
  s.provenance.physics_left = left;
  return s;
}

}  // namespace pushtamp::sim
