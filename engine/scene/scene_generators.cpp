#include "engine/scene/scene_generators.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <nlohmann/json.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/common/rotation.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::scene {

using nlohmann::json;

namespace {

// platform-independent uniform doubles from a seeded mt19937_64
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  explicit Rng(std::seed_seq& seq) : engine_(seq) {}
  double Uniform(double lo, double hi) {
    const double u = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  }

 private:
  std::mt19937_64 engine_;
};

Box MakeBlock(const GeneratorConfig& c, int index, const Eigen::Vector2d& xy, double yaw_rad) {
  Box b;
  b.name = "block_" + std::to_string(index);
  b.size_m = Eigen::Vector3d::Constant(c.block_edge_m);
  b.mass_kg = c.block_mass_kg;
  b.friction = c.block_friction;
  b.set_X_WB(PoseFromXyzYaw({xy.x(), xy.y(), c.block_edge_m / 2.0}, yaw_rad));
  return b;
}

bool InsideRegion(const Box& b, const Eigen::Vector2d& centre, const Eigen::Vector2d& size) {
  for (const Eigen::Vector2d& p : FootprintCorners(b)) {
    if (std::abs(p.x() - centre.x()) > size.x() / 2 || std::abs(p.y() - centre.y()) > size.y() / 2) return false;
  }
  return true;
}

// true if the candidate keeps gap_m from placed[begin, end)
bool Clear(const Box& candidate, const std::vector<Box>& placed, size_t begin, size_t end, double gap_m) {
  for (size_t i = begin; i < std::min(end, placed.size()); ++i) {
    if (FootprintsOverlap(candidate, placed[i], gap_m)) return false;
  }
  return true;
}

// add blocks at random until `total`; false if one cannot be placed
bool PlaceRandomBlocks(Scene& s, int total, double gap_first_m, size_t gap_first_count, double gap_m,
                       const GeneratorConfig& c, Rng& rng) {
  constexpr int kTriesPerBlock = 500;
  const Eigen::Vector2d centre = c.bin.center_xy_m;
  const Eigen::Vector2d half = c.centre_region_m / 2.0;
  while (static_cast<int>(s.blocks.size()) < total) {
    bool placed = false;
    for (int t = 0; t < kTriesPerBlock && !placed; ++t) {
      const Eigen::Vector2d xy(rng.Uniform(centre.x() - half.x(), centre.x() + half.x()),
                               rng.Uniform(centre.y() - half.y(), centre.y() + half.y()));
      const Box b = MakeBlock(c, static_cast<int>(s.blocks.size()), xy, rng.Uniform(-M_PI / 4, M_PI / 4));
      if (!InsideRegion(b, centre, c.centre_region_m)) continue;
      // blocks of the first group (the lattice) keep the wider gap
      if (!Clear(b, s.blocks, 0, gap_first_count, gap_first_m)) continue;
      if (!Clear(b, s.blocks, gap_first_count, s.blocks.size(), gap_m)) continue;
      s.blocks.push_back(b);
      placed = true;
    }
    if (!placed) return false;
  }
  return true;
}

void CheckCount(int num_blocks, int minimum, const std::string& generator) {
  if (num_blocks < minimum || num_blocks > 16) {
    throw Error(generator + " generator: --blocks must be in [" + std::to_string(minimum) + ", 16], got " +
                std::to_string(num_blocks));
  }
}

}  // namespace

bool FootprintsOverlap(const Box& a, const Box& b, double gap_m) {
  // separating axis test over both rectangles' edge normals, half extents grown by gap/2
  const Eigen::Matrix2d Ra = a.q_WB.toRotationMatrix().topLeftCorner<2, 2>();
  const Eigen::Matrix2d Rb = b.q_WB.toRotationMatrix().topLeftCorner<2, 2>();
  const Eigen::Vector2d ha = a.size_m.head<2>() / 2.0 + Eigen::Vector2d::Constant(gap_m / 2.0);
  const Eigen::Vector2d hb = b.size_m.head<2>() / 2.0 + Eigen::Vector2d::Constant(gap_m / 2.0);
  const Eigen::Vector2d d = b.p_WB.head<2>() - a.p_WB.head<2>();
  const Eigen::Vector2d axes[4] = {Ra.col(0), Ra.col(1), Rb.col(0), Rb.col(1)};
  for (const Eigen::Vector2d& n : axes) {
    const double ra = ha.x() * std::abs(n.dot(Ra.col(0))) + ha.y() * std::abs(n.dot(Ra.col(1)));
    const double rb = hb.x() * std::abs(n.dot(Rb.col(0))) + hb.y() * std::abs(n.dot(Rb.col(1)));
    if (std::abs(n.dot(d)) >= ra + rb) return false;
  }
  return true;
}

double FootprintPenetration_m(const Box& a, const Box& b) {
  // the separating axis test's smallest overlap over both rectangles' edge normals
  const Eigen::Matrix2d Ra = a.q_WB.toRotationMatrix().topLeftCorner<2, 2>();
  const Eigen::Matrix2d Rb = b.q_WB.toRotationMatrix().topLeftCorner<2, 2>();
  const Eigen::Vector2d ha = a.size_m.head<2>() / 2.0, hb = b.size_m.head<2>() / 2.0;
  const Eigen::Vector2d d = b.p_WB.head<2>() - a.p_WB.head<2>();
  const Eigen::Vector2d axes[4] = {Ra.col(0), Ra.col(1), Rb.col(0), Rb.col(1)};
  double depth = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& n : axes) {
    const double ra = ha.x() * std::abs(n.dot(Ra.col(0))) + ha.y() * std::abs(n.dot(Ra.col(1)));
    const double rb = hb.x() * std::abs(n.dot(Rb.col(0))) + hb.y() * std::abs(n.dot(Rb.col(1)));
    depth = std::min(depth, ra + rb - std::abs(n.dot(d)));
  }
  return std::max(0.0, depth);
}

namespace {

double PointSegment_m(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

double FootprintGap_m(const Box& a, const Box& b) {
  // convex footprints apart: the nearest corner of one to an edge of the other
  if (FootprintsOverlap(a, b, 0.0)) return 0.0;
  const auto ca = FootprintCorners(a), cb = FootprintCorners(b);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      best = std::min(best, PointSegment_m(ca[i], cb[j], cb[(j + 1) % 4]));
      best = std::min(best, PointSegment_m(cb[i], ca[j], ca[(j + 1) % 4]));
    }
  }
  return best;
}

GeneratorConfig LoadGeneratorConfig(const std::filesystem::path& path) {
  const std::string source = path.string();
  const json j = ParseJsonFile(source);
  const JsonReader root(j, "", source);
  if (root.Integer("schema_version") != 1) {
    throw FieldError(source, "schema_version", "unknown version");
  }
  GeneratorConfig c;
  const JsonReader bin = root.Object("bin");
  c.bin.center_xy_m = bin.Numbers("center_xy_m", 2);
  c.bin.inner_size_m = bin.Numbers("inner_size_m", 2);
  c.bin.wall_thickness_m = bin.Positive("wall_thickness_m");
  c.bin.wall_height_m = bin.Positive("wall_height_m");
  c.bin.wall_mass_kg = bin.Positive("wall_mass_kg");
  c.bin.wall_friction = bin.NonNegative("wall_friction");
  const JsonReader block = root.Object("block");
  c.block_edge_m = block.Positive("edge_m");
  c.block_mass_kg = block.Positive("mass_kg");
  c.block_friction = block.NonNegative("friction");
  const JsonReader plate = root.Object("plate");
  c.plate = MakeDefaultPlate();
  const Eigen::VectorXd plate_xy = plate.Numbers("center_xy_m", 2);
  c.plate.size_m = plate.Numbers("size_m", 3);
  c.plate.p_WB = Eigen::Vector3d(plate_xy[0], plate_xy[1], c.plate.size_m.z() / 2.0);
  c.plate.friction = plate.NonNegative("friction");
  const JsonReader robot = root.Object("robot");
  const Eigen::VectorXd q = robot.Numbers("q_start_rad", 7);
  for (int i = 0; i < 7; ++i) c.robot.q_rad[i] = q[i];
  c.robot.finger_m = robot.NonNegative("finger_m");
  c.centre_region_m = root.Numbers("centre_region_m", 2);
  c.uniform_min_gap_m = root.Object("uniform").NonNegative("min_gap_m");
  const JsonReader lock = root.Object("interlock");
  c.interlock_pitch_m = lock.Positive("pitch_m");
  c.interlock_centre_jitter_m = lock.NonNegative("centre_jitter_m");
  c.interlock_others_min_gap_m = lock.NonNegative("others_min_gap_m");
  const JsonReader cluster = root.Object("cluster");
  const Eigen::VectorXd gap = cluster.Numbers("gap_m", 2);
  c.cluster.gap_min_m = gap[0];
  c.cluster.gap_max_m = gap[1];
  if (!(gap[0] >= 0 && gap[1] >= gap[0])) throw FieldError(source, "cluster.gap_m", "must be [min, max] with 0 <= min <= max");
  c.cluster.centre_jitter_m = cluster.NonNegative("centre_jitter_m");
  c.cluster.yaw_jitter_rad = cluster.NonNegative("yaw_jitter_rad");
  const JsonReader drop = root.Object("dropped");
  c.drop.square_m = drop.Positive("square_m");
  c.drop.release_gap_m = drop.NonNegative("release_gap_m");
  c.drop.fall_s = drop.NonNegative("fall_s");
  c.drop.rest_max_s = drop.NonNegative("rest_max_s");
  c.drop.tries_per_cube = static_cast<int>(drop.Integer("tries_per_cube"));
  if (c.drop.tries_per_cube < 1) throw FieldError(source, "dropped.tries_per_cube", "must be >= 1");
  c.drop.flat_tolerance_m = drop.Positive("flat_tolerance_m");
  c.drop.tilt_tolerance_rad = drop.Positive("tilt_tolerance_rad");
  c.drop.wall_tolerance_m = drop.Positive("wall_tolerance_m");
  if (c.drop.fall_s > 60 || c.drop.rest_max_s > 60) throw FieldError(source, "dropped", "fall_s and rest_max_s must be <= 60");
  // optional (files written before it keep loading): the authors' procedure
  if (root.Has("authors")) {
    const JsonReader authors = root.Object("authors");
    c.authors.square_m = authors.Positive("square_m");
    c.authors.spawn_above_rest_m = authors.NonNegative("spawn_above_rest_m");
    c.authors.fall_s = authors.NonNegative("fall_s");
    c.authors.gravity_mps2 = authors.Positive("gravity_mps2");
    c.authors.fall_solver_iterations = static_cast<int>(authors.Integer("fall_solver_iterations"));
    if (c.authors.fall_solver_iterations < 1 || c.authors.fall_solver_iterations > 1000) {
      throw FieldError(source, "authors.fall_solver_iterations", "must be in [1, 1000]");
    }
    c.authors.fall_split_impulse_depth_m = authors.NonNegative("fall_split_impulse_depth_m");
    c.authors.upright_tilt_rad = authors.Positive("upright_tilt_rad");
    c.authors.settle_max_s = authors.NonNegative("settle_max_s");
    // optional: configs from before the restart check keep loading (with the defaults)
    if (authors.Has("restart_settles")) c.authors.restart_settles = static_cast<int>(authors.Integer("restart_settles"));
    if (c.authors.restart_settles < 0 || c.authors.restart_settles > 10) {
      throw FieldError(source, "authors.restart_settles", "expected 0..10");
    }
    if (authors.Has("restart_tolerance_m")) c.authors.restart_tolerance_m = authors.Positive("restart_tolerance_m");
    if (c.authors.fall_s > 60 || c.authors.settle_max_s > 60) {
      throw FieldError(source, "authors", "fall_s and settle_max_s must be <= 60");
    }
  }
  c.max_attempts = static_cast<int>(root.Integer("max_attempts"));
  if (c.max_attempts < 1) throw FieldError(source, "max_attempts", "must be >= 1");
  if (c.interlock_pitch_m < c.block_edge_m) {
    throw FieldError(source, "interlock.pitch_m", "must be at least the block edge");
  }
  return c;
}

GeneratorConfig DefaultGeneratorConfig() { return LoadGeneratorConfig(AssetPath("config/scene_defaults.json")); }

Scene EmptyScene(const GeneratorConfig& c) {
  Scene s;
  s.bin = c.bin;
  s.walls = MakeWalls(c.bin);
  s.plate = c.plate;
  s.robot = c.robot;
  return s;
}

Scene GenerateUniform(int num_blocks, std::uint64_t seed, const GeneratorConfig& c) {
  CheckCount(num_blocks, 0, "uniform");
  Rng rng(seed);
  for (int attempt = 0; attempt < c.max_attempts; ++attempt) {
    Scene s = EmptyScene(c);
    s.provenance = {"uniform", seed, std::nullopt};
    if (PlaceRandomBlocks(s, num_blocks, c.uniform_min_gap_m, 0, c.uniform_min_gap_m, c, rng)) return s;
  }
  throw Error("uniform generator: could not place " + std::to_string(num_blocks) + " blocks in the centre region after " +
              std::to_string(c.max_attempts) + " attempts (seed " + std::to_string(seed) + ")");
}

Scene GenerateInterlock(int num_blocks, std::uint64_t seed, const GeneratorConfig& c) {
  CheckCount(num_blocks, 4, "interlock");
  Rng rng(seed);
  for (int attempt = 0; attempt < c.max_attempts; ++attempt) {
    Scene s = EmptyScene(c);
    s.provenance = {"interlock", seed, std::nullopt};
    // the 2 x 2 lattice, rotated together, centred within the jitter of the bin centre
    const double yaw = rng.Uniform(-M_PI / 4, M_PI / 4);
    const double j = c.interlock_centre_jitter_m;
    const Eigen::Vector2d centre = c.bin.center_xy_m + Eigen::Vector2d(rng.Uniform(-j, j), rng.Uniform(-j, j));
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
    const double h = c.interlock_pitch_m / 2.0;
    const Eigen::Vector2d offsets[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
    for (int i = 0; i < 4; ++i) s.blocks.push_back(MakeBlock(c, i, centre + R * offsets[i], yaw));
    if (PlaceRandomBlocks(s, num_blocks, c.interlock_others_min_gap_m, 4, c.uniform_min_gap_m, c, rng)) return s;
  }
  throw Error("interlock generator: could not place " + std::to_string(num_blocks) + " blocks after " +
              std::to_string(c.max_attempts) + " attempts (seed " + std::to_string(seed) + ")");
}

Scene GenerateCluster(int num_blocks, std::uint64_t seed, const GeneratorConfig& c) {
  CheckCount(num_blocks, 1, "cluster");
  Rng rng(seed);
  const int dx[4] = {1, 0, -1, 0}, dy[4] = {0, 1, 0, -1};
  for (int attempt = 0; attempt < c.max_attempts; ++attempt) {
    // the shape: grown one free neighbour cell at a time
    std::vector<Eigen::Vector2i> cells{{0, 0}};
    while (static_cast<int>(cells.size()) < num_blocks) {
      std::vector<Eigen::Vector2i> frontier;
      for (const Eigen::Vector2i& cell : cells) {
        for (int k = 0; k < 4; ++k) {
          const Eigen::Vector2i n(cell.x() + dx[k], cell.y() + dy[k]);
          if (std::find(cells.begin(), cells.end(), n) == cells.end() &&
              std::find(frontier.begin(), frontier.end(), n) == frontier.end()) {
            frontier.push_back(n);
          }
        }
      }
      const auto pick = static_cast<size_t>(rng.Uniform(0, static_cast<double>(frontier.size())));
      cells.push_back(frontier[std::min(pick, frontier.size() - 1)]);
    }
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2i& cell : cells) mean += cell.cast<double>() / num_blocks;
    // the lattice, turned and placed as one
    const double pitch = c.block_edge_m + rng.Uniform(c.cluster.gap_min_m, c.cluster.gap_max_m);
    const double yaw = rng.Uniform(-M_PI / 4, M_PI / 4);
    const double j = c.cluster.centre_jitter_m;
    const Eigen::Vector2d centre = c.bin.center_xy_m + Eigen::Vector2d(rng.Uniform(-j, j), rng.Uniform(-j, j));
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
    Scene s = EmptyScene(c);
    s.provenance = {"cluster", seed, std::nullopt};
    bool fits = true;
    for (int i = 0; i < num_blocks && fits; ++i) {
      const Eigen::Vector2d xy = centre + R * ((cells[i].cast<double>() - mean) * pitch);
      // a cube turned by t reaches about edge / 2 * t farther: at most half the gap, so no overlap
      const double yj = std::min(c.cluster.yaw_jitter_rad, (pitch - c.block_edge_m) / c.block_edge_m);
      const Box b = MakeBlock(c, i, xy, yaw + rng.Uniform(-yj, yj));
      fits = InsideRegion(b, c.bin.center_xy_m, c.centre_region_m) && Clear(b, s.blocks, 0, s.blocks.size(), 0.0);
      s.blocks.push_back(b);
    }
    if (fits) return s;
  }
  throw Error("cluster generator: could not place " + std::to_string(num_blocks) + " blocks after " +
              std::to_string(c.max_attempts) + " attempts (seed " + std::to_string(seed) + ")");
}

Box DropCandidate(const Scene& s, int index, std::uint64_t seed, int try_index, const GeneratorConfig& c) {
  // seed_seq's mixing is specified by the standard, so every platform draws the same pose
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(try_index)};
  Rng rng(seq);
  const Eigen::Vector2d centre = c.bin.center_xy_m;
  const double half = c.drop.square_m / 2.0;
  const Eigen::Vector2d xy(rng.Uniform(centre.x() - half, centre.x() + half),
                           rng.Uniform(centre.y() - half, centre.y() + half));
  Box b = MakeBlock(c, index, xy, rng.Uniform(-M_PI / 4, M_PI / 4));
  // released above every cube whose footprint it shares, so it never starts inside one
  double floor_z = 0.0;
  for (const Box& under : s.blocks) {
    if (FootprintsOverlap(b, under, 0.0)) floor_z = std::max(floor_z, under.p_WB.z() + c.block_edge_m / 2.0);
  }
  b.p_WB.z() = floor_z + c.drop.release_gap_m + c.block_edge_m / 2.0;
  return b;
}

Box AuthorsSpawn(int index, std::uint64_t seed, const GeneratorConfig& c) {
  // one draw per cube, in the order they draw theirs: x, y, yaw
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index), 0x61757468u};
  Rng rng(seq);
  const Eigen::Vector2d centre = c.bin.center_xy_m;
  const double half = c.authors.square_m / 2.0;
  const Eigen::Vector2d xy(rng.Uniform(centre.x() - half, centre.x() + half),
                           rng.Uniform(centre.y() - half, centre.y() + half));
  Box b = MakeBlock(c, index, xy, rng.Uniform(-M_PI, M_PI));
  b.p_WB.z() += c.authors.spawn_above_rest_m;
  return b;
}

Scene Generate(const std::string& generator, int num_blocks, std::uint64_t seed, const GeneratorConfig& c) {
  if (generator == "uniform") return GenerateUniform(num_blocks, seed, c);
  if (generator == "interlock") return GenerateInterlock(num_blocks, seed, c);
  if (generator == "cluster") return GenerateCluster(num_blocks, seed, c);
  if (generator == "dropped" || generator == "authors") {
    throw Error("the " + generator + " scene generator needs physics: use sim::GenerateScene");
  }
  throw Error("unknown scene generator '" + generator + "' (expected uniform, interlock, cluster, dropped or authors)");
}

}  // namespace pushtamp::scene
