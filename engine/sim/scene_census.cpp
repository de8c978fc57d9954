#include "engine/sim/scene_census.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "engine/common/error.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/world.h"

namespace pushtamp::sim {

namespace {

bool IsBlock(const scene::Scene& s, const std::string& name) { return s.FindBlock(name) != nullptr; }

bool IsWall(const scene::Scene& s, const std::string& name) {
  return std::any_of(s.walls.begin(), s.walls.end(), [&](const scene::Box& w) { return w.name == name; });
}

double LowestCorner_m(const scene::Box& b) {
  const Eigen::Vector3d h = b.q_WB.toRotationMatrix().cwiseAbs() * (b.size_m / 2.0);
  return b.p_WB.z() - h.z();
}

double HighestCorner_m(const scene::Box& b) {
  const Eigen::Vector3d h = b.q_WB.toRotationMatrix().cwiseAbs() * (b.size_m / 2.0);
  return b.p_WB.z() + h.z();
}

}  // namespace

double TiltFromFlat_rad(const scene::Box& b) {
  const Eigen::Matrix3d R = b.q_WB.toRotationMatrix();
  return std::acos(std::min(1.0, R.row(2).cwiseAbs().maxCoeff()));
}

scene::Box CanonicalCubeFrame(const scene::Box& block) {
  const Eigen::Vector3d& e = block.size_m;
  // only a cube has these symmetries (a cylinder or mesh with a cube's bounds has not)
  if (!block.is_box()) return block;
  if (std::abs(e.x() - e.y()) > 1e-12 || std::abs(e.y() - e.z()) > 1e-12) return block;
  // the rotation of the cube's symmetry group that makes the most upright axis the new z
  const Eigen::Matrix3d R = block.q_WB.toRotationMatrix();
  int up = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(R(2, k)) > std::abs(R(2, up))) up = k;
  }
  const double sign = R(2, up) >= 0 ? 1.0 : -1.0;
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();  // columns: the new axes in the old frame
  P(up, 2) = sign;
  P((up + 1) % 3, 0) = 1.0;
  P.col(1) = P.col(2).cross(P.col(0));
  scene::Box out = block;
  out.q_WB = Eigen::Quaterniond(R * P).normalized();
  return out;
}

scene::PhysicsLeft Census(const scene::Scene& s, const CensusTolerances& tol) {
  // its tilted / resting / leaning tests read a block's corners from its box size
  for (const scene::Box& b : s.blocks) {
    if (!b.is_box()) {
      throw Error("census: block '" + b.name + "' is a " + scene::ShapeKindName(b.shape.kind) +
                  "; the census knows boxes only");
    }
  }
  scene::PhysicsLeft left;
  World world(s, nullptr);
  // every pair of touching bodies, by name, each once
  std::multimap<std::string, std::string> touches;
  for (const Contact& c : world.Contacts(tol.touch_m)) {
    touches.emplace(c.body_a, c.body_b);
    touches.emplace(c.body_b, c.body_a);
    if (IsBlock(s, c.body_a) && IsBlock(s, c.body_b)) {
      left.touching.emplace_back(std::min(c.body_a, c.body_b), std::max(c.body_a, c.body_b));
    }
  }
  // bullet's box-box test finds no point between boxes exactly face to face (as physics leaves
  // cubes pushed apart without velocity): cubes side by side touch when their footprints do, and a
  // cube touches one under it when its bottom lies on that one's top and their footprints overlap
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    for (size_t j = i + 1; j < s.blocks.size(); ++j) {
      const scene::Box &a = s.blocks[i], &b = s.blocks[j];
      const bool beside = std::abs(a.p_WB.z() - b.p_WB.z()) < 0.5 * std::min(a.size_m.z(), b.size_m.z()) &&
                          scene::FootprintGap_m(a, b) < tol.touch_m;
      const bool stacked = (std::abs(LowestCorner_m(a) - HighestCorner_m(b)) < tol.touch_m ||
                            std::abs(LowestCorner_m(b) - HighestCorner_m(a)) < tol.touch_m) &&
                           scene::FootprintsOverlap(a, b, 0.0);
      if (!beside && !stacked) continue;
      left.touching.emplace_back(std::min(a.name, b.name), std::max(a.name, b.name));
      touches.emplace(a.name, b.name);
      touches.emplace(b.name, a.name);
    }
  }
  std::sort(left.touching.begin(), left.touching.end());
  left.touching.erase(std::unique(left.touching.begin(), left.touching.end()), left.touching.end());
  for (const scene::Box& b : s.blocks) {
    const bool tilted = TiltFromFlat_rad(b) > tol.tilt_rad;
    if (tilted) left.tilted.push_back(b.name);
    const bool off_floor = LowestCorner_m(b) > tol.off_floor_m;
    const auto [first, last] = touches.equal_range(b.name);
    std::string under, wall;
    for (auto it = first; it != last; ++it) {
      const scene::Box* other = s.FindBlock(it->second);
      if (other && other->p_WB.z() < b.p_WB.z() - 1e-4 && (under.empty() || it->second < under)) under = it->second;
      if (IsWall(s, it->second) && (wall.empty() || it->second < wall)) wall = it->second;
    }
    if (off_floor && !under.empty()) left.resting_on.emplace_back(b.name, under);
    if (tilted && !wall.empty()) left.leaning_on_wall.emplace_back(b.name, wall);
  }
  return left;
}

std::vector<double> NearestGaps_m(const scene::Scene& s) {
  std::vector<double> out(s.blocks.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    for (size_t j = i + 1; j < s.blocks.size(); ++j) {
      const double g = scene::FootprintGap_m(s.blocks[i], s.blocks[j]);
      out[i] = std::min(out[i], g);
      out[j] = std::min(out[j], g);
    }
  }
  return out;
}

}  // namespace pushtamp::sim
