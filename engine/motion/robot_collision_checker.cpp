#include "engine/motion/robot_collision_checker.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace pushtamp::motion {

namespace {

// independent positions on the tree path between two links
std::set<int> PositionsBetween(const robot::KinematicTree& tree, int a, int b) {
  auto ancestors = [&](int link) {
    std::vector<int> chain{link};
    while (tree.links()[link].parent_joint >= 0) {
      link = tree.joints()[tree.links()[link].parent_joint].parent_link;
      chain.push_back(link);
    }
    return chain;
  };
  const std::vector<int> up_a = ancestors(a), up_b = ancestors(b);
  std::set<int> positions;
  auto climb = [&](const std::vector<int>& up, const std::vector<int>& other) {
    for (int link : up) {
      if (std::find(other.begin(), other.end(), link) != other.end()) return;  // common ancestor
      const robot::Joint& j = tree.joints()[tree.links()[link].parent_joint];
      if (j.position_index >= 0) positions.insert(j.position_index);
      if (j.mimic_index >= 0) positions.insert(j.mimic_index);
    }
  };
  climb(up_a, up_b);
  climb(up_b, up_a);
  return positions;
}

}  // namespace

RobotCollisionChecker::RobotCollisionChecker(const robot::RobotModel& model, sim::World& world,
                                             const MotionConfig& config, const Eigen::VectorXd& q_reference)
    : model_(model), world_(world) {
  const robot::KinematicTree& tree = model.tree;
  const std::vector<std::string> bodies = world.robot_link_bodies();
  std::set<std::pair<std::string, std::string>> extra;
  for (const auto& [a, b] : config.extra_allowed_self_pairs) {
    extra.insert({a, b});
    extra.insert({b, a});
  }
  std::vector<std::pair<std::string, std::string>> candidates;
  for (size_t i = 0; i < bodies.size(); ++i) {
    for (size_t k = i + 1; k < bodies.size(); ++k) {
      const int a = tree.LinkIndex(bodies[i]), b = tree.LinkIndex(bodies[k]);
      if (PositionsBetween(tree, a, b).size() <= 1) continue;
      if (extra.count({bodies[i], bodies[k]})) continue;
      candidates.emplace_back(bodies[i], bodies[k]);
    }
  }
  // drop the pairs that already touch at the reference configuration
  world.SetRobotPositions(q_reference);
  const sim::CollisionFilter probe = world.MakeCollisionFilter({}, bodies, candidates);
  std::set<std::pair<std::string, std::string>> touching;
  for (const sim::Contact& c : world.RobotContacts(probe)) {
    touching.insert({c.body_a, c.body_b});
    touching.insert({c.body_b, c.body_a});
  }
  for (const auto& p : candidates) (touching.count(p) ? dropped_ : self_pairs_).push_back(p);
  full_ = world.MakeCollisionFilter({}, {}, self_pairs_);
}

bool RobotCollisionChecker::Valid(const Eigen::VectorXd& q_full) { return Valid(q_full, full_); }

bool RobotCollisionChecker::Valid(const Eigen::VectorXd& q_full, const sim::CollisionFilter& filter) {
  ++checks_;
  // joint limits first: they are cheap
  const Eigen::VectorXd lo = model_.tree.LowerLimits(), hi = model_.tree.UpperLimits();
  for (int i = 0; i < q_full.size(); ++i) {
    if (q_full[i] < lo[i] - 1e-9 || q_full[i] > hi[i] + 1e-9) return false;
  }
  world_.SetRobotPositions(q_full);
  return !world_.RobotInCollision(filter);
}

bool RobotCollisionChecker::SegmentValid(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double resolution_rad,
                                         const sim::CollisionFilter& filter) {
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / resolution_rad)));
  for (int i = 0; i <= steps; ++i) {
    if (!Valid(a + (b - a) * (static_cast<double>(i) / steps), filter)) return false;
  }
  return true;
}

std::vector<sim::Contact> RobotCollisionChecker::Contacts(const Eigen::VectorXd& q_full,
                                                          const sim::CollisionFilter& filter) {
  world_.SetRobotPositions(q_full);
  return world_.RobotContacts(filter);
}

sim::CollisionFilter RobotCollisionChecker::MakeFilter(const std::vector<std::string>& ignore_bodies,
                                                       const std::vector<std::string>& skip_links) const {
  return world_.MakeCollisionFilter(ignore_bodies, skip_links, self_pairs_);
}

}  // namespace pushtamp::motion
