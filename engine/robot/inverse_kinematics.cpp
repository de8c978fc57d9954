#include "engine/robot/inverse_kinematics.h"

#include <algorithm>
#include <random>

#include "engine/common/error.h"
#include "engine/common/rotation.h"

namespace pushtamp::robot {

InverseKinematics::InverseKinematics(const KinematicTree& tree, const std::string& root_link,
                                     const std::string& tip_link)
    : tree_(tree),
      root_(tree.LinkIndex(root_link)),
      tip_(tree.LinkIndex(tip_link)),
      chain_(tree.ChainPositions(root_, tip_)),
      lower_(tree.LowerLimits()),
      upper_(tree.UpperLimits()) {
  if (chain_.empty()) throw Error("ik: no movable joint between '" + root_link + "' and '" + tip_link + "'");
}

namespace {

struct PoseError {
  Eigen::Matrix<double, 6, 1> e;  // weighted [position; rotation] error in world
  double position_m = 0.0, rotation_rad = 0.0;
  double cost = 0.0;
};

PoseError ComputeError(const Eigen::Isometry3d& X_WT, const Eigen::Isometry3d& X_W_root, const Eigen::Isometry3d& X_W_tip,
                       double weight) {
  PoseError err;
  const Eigen::Isometry3d target = X_W_root * X_WT;
  err.e.head<3>() = target.translation() - X_W_tip.translation();
  const Eigen::AngleAxisd aa(target.linear() * X_W_tip.linear().transpose());
  err.e.tail<3>() = weight * aa.angle() * aa.axis();
  err.position_m = err.e.head<3>().norm();
  err.rotation_rad = aa.angle();
  err.cost = err.e.squaredNorm();
  return err;
}

}  // namespace

IkResult InverseKinematics::Solve(const Eigen::Isometry3d& X_WT, const Eigen::VectorXd& q_seed,
                                  const IkOptions& options) const {
  if (q_seed.size() != tree_.num_positions()) {
    throw Error("ik: seed has " + std::to_string(q_seed.size()) + " positions, robot has " +
                std::to_string(tree_.num_positions()));
  }
  const int n = static_cast<int>(chain_.size());
  const double w = options.rotation_weight_m_per_rad;
  std::mt19937_64 rng(options.seed);
  IkResult best;
  best.q = q_seed;
  double best_cost = std::numeric_limits<double>::infinity();

  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    Eigen::VectorXd q = q_seed;
    for (int i = 0; i < n; ++i) q[chain_[i]] = std::clamp(q[chain_[i]], lower_[chain_[i]], upper_[chain_[i]]);
    if (attempt > 0) {
      for (int i = 0; i < n; ++i) {
        const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
        q[chain_[i]] = lower_[chain_[i]] + u * (upper_[chain_[i]] - lower_[chain_[i]]);
      }
    }
    std::vector<Eigen::Isometry3d> X_WL = tree_.LinkPoses(q);
    PoseError err = ComputeError(X_WT, X_WL[root_], X_WL[tip_], w);
    double lambda = 1e-2;
    int it = 0;
    for (; it < options.max_iterations; ++it) {
      if (err.position_m < options.position_tolerance_m && err.rotation_rad < options.rotation_tolerance_rad) break;
      const Eigen::MatrixXd J_full = tree_.JacobianFromPoses(X_WL, tip_);
      Eigen::MatrixXd J(6, n);
      for (int i = 0; i < n; ++i) J.col(i) = J_full.col(chain_[i]);
      J.bottomRows<3>() *= w;
      // damped least squares step; shrink the damping after a good step, grow it after a bad one
      bool improved = false;
      for (int tries = 0; tries < 8 && !improved; ++tries) {
        const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
        Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(err.e);
        const double step = dq.cwiseAbs().maxCoeff();
        if (step > 0.5) dq *= 0.5 / step;
        Eigen::VectorXd q_new = q;
        for (int i = 0; i < n; ++i) {
          q_new[chain_[i]] = std::clamp(q[chain_[i]] + dq[i], lower_[chain_[i]], upper_[chain_[i]]);
        }
        std::vector<Eigen::Isometry3d> X_new = tree_.LinkPoses(q_new);
        PoseError err_new = ComputeError(X_WT, X_new[root_], X_new[tip_], w);
        if (err_new.cost < err.cost) {
          q = q_new;
          X_WL = std::move(X_new);
          err = err_new;
          lambda = std::max(lambda * 0.3, 1e-6);
          improved = true;
        } else {
          lambda = std::min(lambda * 10.0, 1e3);
        }
      }
      if (!improved) break;  // stuck against a limit or in a local minimum: restart
    }
    best.iterations += it;
    if (err.cost < best_cost) {
      best_cost = err.cost;
      best.q = q;
      best.position_error_m = err.position_m;
      best.rotation_error_rad = err.rotation_rad;
    }
    best.attempts = attempt + 1;
    if (err.position_m < options.position_tolerance_m && err.rotation_rad < options.rotation_tolerance_rad) {
      best.success = true;
      return best;
    }
  }
  return best;
}

}  // namespace pushtamp::robot
