#include "engine/hybrid/scene_estimator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>


namespace pushtamp::hybrid {

namespace internal {

// the 24 rotations that map a cube onto itself: signed permutation matrices of determinant 1
const std::array<Eigen::Matrix3d, 24>& CubeSymmetryRotations() {
  static const std::array<Eigen::Matrix3d, 24> rotations = [] {
    std::array<Eigen::Matrix3d, 24> out;
    size_t n = 0;
    const std::array<std::array<int, 3>, 6> perms = {{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
    for (const auto& p : perms) {
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
        for (int row = 0; row < 3; ++row) R(row, p[static_cast<size_t>(row)]) = (signs >> row) & 1 ? -1.0 : 1.0;
        if (R.determinant() > 0) out[n++] = R;
      }
    }
    return out;
  }();
  return rotations;
}

}  // namespace internal

void PoseErrors::Include(const PoseErrors& o) {
  cubes = std::max(cubes, o.cubes);
  missed = std::max(missed, o.missed);
  extra = std::max(extra, o.extra);
  max_position_error_m = std::max(max_position_error_m, o.max_position_error_m);
  max_rotation_error_rad = std::max(max_rotation_error_rad, o.max_rotation_error_rad);
}

Eigen::Quaterniond NearestCubeFrame(const Eigen::Quaterniond& q_WB, const Eigen::Quaterniond& q_near, double* angle_rad) {
  const Eigen::Matrix3d R_WB = q_WB.normalized().toRotationMatrix(), R_near = q_near.normalized().toRotationMatrix();
  Eigen::Matrix3d best = R_WB;
  double best_rad = 10.0;
  for (const Eigen::Matrix3d& S : internal::CubeSymmetryRotations()) {
    const Eigen::Matrix3d R = R_WB * S;
    const double rad = Eigen::AngleAxisd(R.transpose() * R_near).angle();
    if (rad < best_rad) {
      best_rad = rad;
      best = R;
    }
  }
  if (angle_rad) *angle_rad = best_rad;
  return Eigen::Quaterniond(best);
}

PoseErrors ComparePoses(const scene::Scene& truth, const scene::Scene& estimate) {
  PoseErrors e;
  e.cubes = static_cast<int>(truth.blocks.size());
  std::map<std::string, const scene::Box*> seen;
  for (const scene::Box& b : estimate.blocks) seen[b.name] = &b;
  for (const scene::Box& t : truth.blocks) {
    const auto it = seen.find(t.name);
    if (it == seen.end()) {
      ++e.missed;
      continue;
    }
    double rad = 0.0;
    NearestCubeFrame(it->second->q_WB, t.q_WB, &rad);
    e.max_position_error_m = std::max(e.max_position_error_m, (it->second->p_WB - t.p_WB).norm());
    e.max_rotation_error_rad = std::max(e.max_rotation_error_rad, rad);
    seen.erase(it);
  }
  e.extra = static_cast<int>(seen.size());
  return e;
}

std::string DescribeMisses(const scene::Scene& truth, const scene::Scene& estimate) {
  std::set<std::string> seen, known;
  for (const scene::Box& b : estimate.blocks) seen.insert(b.name);
  for (const scene::Box& t : truth.blocks) known.insert(t.name);
  std::string out;
  auto add = [&out](const std::string& part) { out += (out.empty() ? "" : "; ") + part; };
  char text[200];
  for (const scene::Box& t : truth.blocks) {
    if (seen.count(t.name)) continue;
    // the cube's tilt: the angle between world z and the nearest of its axes
    const Eigen::Matrix3d R = t.q_WB.normalized().toRotationMatrix();
    const double up = std::max({std::abs(R(2, 0)), std::abs(R(2, 1)), std::abs(R(2, 2))});
    const double tilt_rad = std::acos(std::min(1.0, up));
    const double edge_m = t.size_m.z();
    const double bottom_m = t.p_WB.z() - 0.5 * edge_m;  // above the floor, z = 0
    if (tilt_rad > 0.02) {
      std::snprintf(text, sizeof(text), "%s missed: tilted %.3f rad with its centre %.0f mm up (the estimator fits flat tops only)", t.name.c_str(),
                    tilt_rad, 1000.0 * t.p_WB.z());
    } else {
      const int level = 1 + static_cast<int>(std::lround(bottom_m / edge_m));
      std::snprintf(text, sizeof(text), "%s missed: flat at level %d (%s) with its top %.0f mm up", t.name.c_str(), level,
                    level == 1 ? "on the floor" : "on a cube", 1000.0 * (bottom_m + edge_m));
    }
    add(text);
  }
  for (const scene::Box& b : estimate.blocks) {
    if (known.count(b.name)) continue;
    std::snprintf(text, sizeof(text), "%s seen at x %.3f y %.3f z %.3f m (no true cube within half an edge)", b.name.c_str(),
                  b.p_WB.x(), b.p_WB.y(), b.p_WB.z());
    add(text);
  }
  return out;
}

DepthEstimator::DepthEstimator(pusher::PushOracle& oracle, std::uint64_t seed)
    : DepthEstimator(oracle, seed, perception::DefaultDepthNoiseConfig(), perception::DefaultCubeEstimatorConfig()) {}

DepthEstimator::DepthEstimator(pusher::PushOracle& oracle, std::uint64_t seed, const perception::DepthNoiseConfig& noise,
                               const perception::CubeEstimatorConfig& estimator)
    : oracle_(oracle), seed_(seed), noise_(noise), estimator_(estimator) {}

scene::Scene DepthEstimator::Estimate(const scene::Scene& truth) {
  const perception::ObservationConfig& observation = oracle_.observation_config();
  const cv::Mat depth_mm = perception::SensorDepthMm(oracle_.CameraFrame(truth), &noise_, seed_ * 1000003ULL + images_++);
  const scene::Box block = truth.blocks.empty() ? scene::Box{} : truth.blocks.front();
  perception::SceneEstimate e = perception::EstimateScene(depth_mm, observation.camera, truth, block,
                                                          perception::DepthObservationOptionsOf(observation), estimator_);
  // the true cubes' names and nearest symmetric frames: which cube is which, and a quarter turn,
  // are nothing a camera sees, but bullet's execution finds the cube by name and checks the grasp
  // against its frame
  const perception::CubeMatching m = perception::MatchCubes(truth.blocks, e.cubes.cubes, 0.5 * estimator_.edge_m, &estimator_);
  for (const perception::CubeMatch& c : m.matches) {
    scene::Box& b = e.scene.blocks[static_cast<size_t>(c.estimate)];
    const scene::Box& t = truth.blocks[static_cast<size_t>(c.truth)];
    b.name = t.name;
    b.q_WB = NearestCubeFrame(b.q_WB, t.q_WB);
  }
  for (size_t k = 0; k < m.extra.size(); ++k) {
    e.scene.blocks[static_cast<size_t>(m.extra[k])].name = "unexplained_" + std::to_string(k);
  }
  return e.scene;
}

}  // namespace pushtamp::hybrid
