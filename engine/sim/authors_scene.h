#pragma once

#include <cstdint>

#include "engine/scene/scene_generators.h"

namespace pushtamp::sim {

// the authors' fig. 9 scenes (../shared/reference/pusher.md, config.authors): every cube spawned
// at once at a uniform random centre and yaw in the centred square, overlapping as it may, with
// the walls at their nominal poses; config.authors.fall_s of physics at their gravity; then each
// cube tilted config.authors.upright_tilt_rad or more is set upright where it lies (their rule
// before planning). nothing is ever redrawn. ours, after that: physics until every body rests (at
// most config.authors.settle_max_s) at our gravity, so that the scene is a state at rest and the
// same in every later simulation. the scene's provenance records what physics left (census).
// the same seed and config give the same scene.
scene::Scene GenerateAuthors(int num_blocks, std::uint64_t seed, const scene::GeneratorConfig& config);

}  // namespace pushtamp::sim
