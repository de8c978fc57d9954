#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/robot/kinematic_tree.h"

namespace pushtamp::robot {

struct IkOptions {
  int max_attempts = 40;            // the seed first, then random restarts within the limits
  int max_iterations = 80;          // levenberg-marquardt iterations per attempt
  double position_tolerance_m = 1e-5;
  double rotation_tolerance_rad = 1e-4;
  double rotation_weight_m_per_rad = 0.2;  // how a radian of error compares to metres
  std::uint64_t seed = 0;           // random restarts are reproducible
};

struct IkResult {
  bool success = false;
  Eigen::VectorXd q;                // full position vector (non-chain entries as in the seed)
  double position_error_m = 0.0;
  double rotation_error_rad = 0.0;
  int attempts = 0;
  int iterations = 0;
};

// damped least squares (levenberg-marquardt with adaptive damping) on the chain from root to tip,
// joint limits enforced by clamping every step, random restarts until the tolerances are met.
class InverseKinematics {
 public:
  InverseKinematics(const KinematicTree& tree, const std::string& root_link, const std::string& tip_link);

  // X_WT: the tip link's target pose in the root frame (the world for a fixed-base robot)
  IkResult Solve(const Eigen::Isometry3d& X_WT, const Eigen::VectorXd& q_seed, const IkOptions& options) const;

  const std::vector<int>& chain() const { return chain_; }
  int tip_link() const { return tip_; }

 private:
  const KinematicTree& tree_;
  int root_ = 0, tip_ = 0;
  std::vector<int> chain_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace pushtamp::robot
