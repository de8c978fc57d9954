#include "engine/hybrid/scene_estimator.h"

#include <algorithm>
#include <array>
#include <map>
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
  const perception::CubeMatching m = perception::MatchCubes(truth.blocks, e.cubes.cubes, 0.5 * estimator_.edge_m);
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
