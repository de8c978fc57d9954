#include "engine/sim/dropped_scene.h"

#include <cmath>

#include "engine/common/error.h"
#include "engine/common/rotation.h"
#include "engine/sim/authors_scene.h"
#include "engine/sim/world.h"

namespace pushtamp::sim {

namespace {

enum class Verdict { kKept, kOffFloor, kOutOfBin, kWallMoved };

// the body axis most nearly vertical, and its tilt from the world z axis
std::pair<int, double> UpAxis(const scene::Box& b) {
  const Eigen::Matrix3d R = b.q_WB.toRotationMatrix();
  int up = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(R(2, k)) > std::abs(R(2, up))) up = k;
  }
  return {up, std::acos(std::min(1.0, std::abs(R(2, up))))};
}

bool Flat(const scene::Box& b, const scene::GeneratorConfig& c) {
  return UpAxis(b).second <= c.drop.tilt_tolerance_rad &&
         std::abs(b.p_WB.z() - c.block_edge_m / 2.0) <= c.drop.flat_tolerance_m;
}

// the same cube with the face nearest the floor exactly down, at the same yaw
void SnapFlat(scene::Box& b, const scene::GeneratorConfig& c) {
  const int up = UpAxis(b).first;
  const Eigen::Vector3d side = b.q_WB.toRotationMatrix().col((up + 1) % 3);
  b.set_X_WB(PoseFromXyzYaw({b.p_WB.x(), b.p_WB.y(), c.block_edge_m / 2.0}, std::atan2(side.y(), side.x())));
}

Verdict Judge(const scene::Scene& s, const scene::Scene& empty, bool at_rest, const scene::GeneratorConfig& c) {
  for (size_t i = 0; i < s.walls.size(); ++i) {
    if ((s.walls[i].p_WB - empty.walls[i].p_WB).norm() > c.drop.wall_tolerance_m) return Verdict::kWallMoved;
  }
  if (!at_rest) return Verdict::kOffFloor;
  for (const scene::Box& b : s.blocks) {
    if (!Flat(b, c)) return Verdict::kOffFloor;
    if (!scene::FootprintInsideBin(b, s.bin, 0.0)) return Verdict::kOutOfBin;
  }
  return Verdict::kKept;
}

// releases cube `index` into s until a release is kept (s then holds it) or the tries run out
bool DropOne(scene::Scene& s, const scene::Scene& empty, int index, std::uint64_t seed, int attempt,
             const scene::GeneratorConfig& c, DropReport& r) {
  for (int t = 0; t < c.drop.tries_per_cube; ++t) {
    ++r.releases;
    scene::Scene trial = s;
    trial.blocks.push_back(scene::DropCandidate(s, index, seed, attempt * c.drop.tries_per_cube + t, c));
    World world(trial, nullptr);
    world.Step(static_cast<int>(std::lround(c.drop.fall_s / world.options().time_step_s)));
    const bool at_rest = world.Settle(c.drop.rest_max_s).settled;
    world.ReadBack(trial);
    switch (Judge(trial, empty, at_rest, c)) {
      case Verdict::kKept: s = std::move(trial); return true;
      case Verdict::kOffFloor: ++r.refused_off_floor; break;
      case Verdict::kOutOfBin: ++r.refused_out_of_bin; break;
      case Verdict::kWallMoved: ++r.refused_wall_moved; break;
    }
  }
  return false;
}

}  // namespace

scene::Scene GenerateDropped(int num_blocks, std::uint64_t seed, const scene::GeneratorConfig& c, DropReport* report) {
  if (num_blocks < 0 || num_blocks > 16) {
    throw Error("dropped generator: --blocks must be in [0, 16], got " + std::to_string(num_blocks));
  }
  DropReport r;
  const scene::Scene empty = scene::EmptyScene(c);
  for (int attempt = 0; attempt < c.max_attempts; ++attempt) {
    ++r.attempts;
    scene::Scene s = empty;
    s.provenance = {"dropped", seed, std::nullopt};
    bool complete = true;
    for (int i = 0; i < num_blocks && complete; ++i) complete = DropOne(s, empty, i, seed, attempt, c, r);
    if (!complete) continue;
    // the walls stay where the physics left them (within the tolerance of nominal): set back, a
    // wall could overlap a cube resting against it
    for (scene::Box& b : s.blocks) SnapFlat(b, c);
    if (report) *report = r;
    return s;
  }
  if (report) *report = r;
  throw Error("dropped generator: seed " + std::to_string(seed) + " found no way to drop " + std::to_string(num_blocks) +
              " cubes flat into the bin in " + std::to_string(c.max_attempts) + " scenes of " +
              std::to_string(c.drop.tries_per_cube) + " releases a cube (" + std::to_string(r.refused_off_floor) +
              " releases ended on another cube, tilted or moving, " + std::to_string(r.refused_out_of_bin) +
              " out of the bin, " + std::to_string(r.refused_wall_moved) + " with a wall moved)");
}

scene::Scene GenerateScene(const std::string& generator, int num_blocks, std::uint64_t seed,
                           const scene::GeneratorConfig& c) {
  if (generator == "dropped") return GenerateDropped(num_blocks, seed, c);
  if (generator == "authors") return GenerateAuthors(num_blocks, seed, c);
  return scene::Generate(generator, num_blocks, seed, c);
}

}  // namespace pushtamp::sim
