#include "engine/robot/kinematic_tree.h"

#include "engine/common/error.h"

namespace pushtamp::robot {

int KinematicTree::LinkIndex(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
    if (links_[i].name == name) return i;
  }
  throw Error("robot '" + name_ + "' has no link named '" + name + "'");
}

int KinematicTree::JointIndex(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(joints_.size()); ++i) {
    if (joints_[i].name == name) return i;
  }
  throw Error("robot '" + name_ + "' has no joint named '" + name + "'");
}

int KinematicTree::PositionIndex(const std::string& joint_name) const {
  const Joint& j = joints_[JointIndex(joint_name)];
  if (j.position_index < 0) throw Error("joint '" + joint_name + "' has no position of its own (fixed or mimic)");
  return j.position_index;
}

Eigen::VectorXd KinematicTree::LowerLimits() const {
  Eigen::VectorXd v(num_positions());
  for (int i = 0; i < num_positions(); ++i) v[i] = position_joint(i).lower;
  return v;
}

Eigen::VectorXd KinematicTree::UpperLimits() const {
  Eigen::VectorXd v(num_positions());
  for (int i = 0; i < num_positions(); ++i) v[i] = position_joint(i).upper;
  return v;
}

Eigen::VectorXd KinematicTree::MaxVelocities() const {
  Eigen::VectorXd v(num_positions());
  for (int i = 0; i < num_positions(); ++i) v[i] = position_joint(i).max_velocity;
  return v;
}

Eigen::VectorXd KinematicTree::MidConfiguration() const { return (LowerLimits() + UpperLimits()) / 2.0; }

namespace {

// the joint's motion for value v: rotation or translation along the axis
Eigen::Isometry3d JointMotion(const Joint& j, double v) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (j.kind == Joint::Kind::kRevolute || j.kind == Joint::Kind::kContinuous) {
    X.linear() = Eigen::AngleAxisd(v, j.axis_J).toRotationMatrix();
  } else if (j.kind == Joint::Kind::kPrismatic) {
    X.translation() = v * j.axis_J;
  }
  return X;
}

double JointValue(const Joint& j, const Eigen::VectorXd& q) {
  if (j.position_index >= 0) return q[j.position_index];
  if (j.mimic_index >= 0) return j.mimic_multiplier * q[j.mimic_index] + j.mimic_offset;
  return 0.0;
}

}  // namespace

std::vector<Eigen::Isometry3d> KinematicTree::LinkPoses(const Eigen::VectorXd& q) const {
  if (q.size() != num_positions()) {
    throw Error("robot '" + name_ + "': expected " + std::to_string(num_positions()) + " joint positions, got " +
                std::to_string(q.size()));
  }
  std::vector<Eigen::Isometry3d> X_WL(links_.size(), Eigen::Isometry3d::Identity());
  for (int ji : joint_order_) {
    const Joint& j = joints_[ji];
    X_WL[j.child_link] = X_WL[j.parent_link] * j.X_PJ * JointMotion(j, JointValue(j, q));
  }
  return X_WL;
}

Eigen::Isometry3d KinematicTree::LinkPose(const Eigen::VectorXd& q, int link) const { return LinkPoses(q)[link]; }

std::vector<int> KinematicTree::ChainPositions(int root_link, int tip_link) const {
  std::vector<int> reversed;
  int link = tip_link;
  while (link != root_link) {
    const int pj = links_[link].parent_joint;
    if (pj < 0) {
      throw Error("link '" + links_[root_link].name + "' is not an ancestor of '" + links_[tip_link].name + "'");
    }
    if (joints_[pj].position_index >= 0) reversed.push_back(joints_[pj].position_index);
    link = joints_[pj].parent_link;
  }
  return {reversed.rbegin(), reversed.rend()};
}

Eigen::MatrixXd KinematicTree::Jacobian(const Eigen::VectorXd& q, int link, const Eigen::Vector3d& p_L) const {
  return JacobianFromPoses(LinkPoses(q), link, p_L);
}

Eigen::MatrixXd KinematicTree::JacobianFromPoses(const std::vector<Eigen::Isometry3d>& X_WL, int link,
                                                 const Eigen::Vector3d& p_L) const {
  const Eigen::Vector3d p_WP = X_WL[link] * p_L;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, num_positions());
  // walk from the link to the root; every movable joint on the way contributes a column
  for (int l = link; links_[l].parent_joint >= 0; l = joints_[links_[l].parent_joint].parent_link) {
    const Joint& j = joints_[links_[l].parent_joint];
    if (j.kind == Joint::Kind::kFixed) continue;
    const Eigen::Isometry3d X_WJ = X_WL[j.parent_link] * j.X_PJ;
    const Eigen::Vector3d axis_W = X_WJ.linear() * j.axis_J;
    Eigen::Matrix<double, 6, 1> column = Eigen::Matrix<double, 6, 1>::Zero();
    if (j.kind == Joint::Kind::kPrismatic) {
      column.head<3>() = axis_W;
    } else {
      column.head<3>() = axis_W.cross(p_WP - X_WJ.translation());
      column.tail<3>() = axis_W;
    }
    if (j.position_index >= 0) {
      J.col(j.position_index) += column;
    } else if (j.mimic_index >= 0) {
      J.col(j.mimic_index) += j.mimic_multiplier * column;
    }
  }
  return J;
}

bool KinematicTree::Adjacent(int link_a, int link_b) const {
  auto parent_of = [&](int l) { return links_[l].parent_joint < 0 ? -1 : joints_[links_[l].parent_joint].parent_link; };
  return parent_of(link_a) == link_b || parent_of(link_b) == link_a;
}

}  // namespace pushtamp::robot
