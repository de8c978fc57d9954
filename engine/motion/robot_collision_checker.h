#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/motion/motion_config.h"
#include "engine/robot/robot_model.h"
#include "engine/sim/world.h"

namespace pushtamp::motion {

// robot configurations against a bullet world: every link against walls, blocks, plate and
// floor, and link pairs against each other. self pairs: every pair of links with geometry,
// minus pairs joined through at most one independent joint (adjacent, or across fixed joints),
// minus pairs already touching at the reference configuration, minus the config's extra pairs.
class RobotCollisionChecker {
 public:
  RobotCollisionChecker(const robot::RobotModel& model, sim::World& world, const MotionConfig& config,
                        const Eigen::VectorXd& q_reference);

  // full check: all links against the world and the self pairs
  bool Valid(const Eigen::VectorXd& q_full);
  bool Valid(const Eigen::VectorXd& q_full, const sim::CollisionFilter& filter);
  // every joint-space point from a to b at most `resolution_rad` apart (both ends included)
  bool SegmentValid(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double resolution_rad,
                    const sim::CollisionFilter& filter);
  bool SegmentValid(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double resolution_rad) {
    return SegmentValid(a, b, resolution_rad, full_);
  }
  // the contacts behind a failed check, named
  std::vector<sim::Contact> Contacts(const Eigen::VectorXd& q_full, const sim::CollisionFilter& filter);
  std::vector<sim::Contact> Contacts(const Eigen::VectorXd& q_full) { return Contacts(q_full, full_); }

  // a filter that ignores some bodies (e.g. the blocks a push moves) and does not check some links
  // against the world (self pairs stay)
  sim::CollisionFilter MakeFilter(const std::vector<std::string>& ignore_bodies,
                                  const std::vector<std::string>& skip_links) const;
  const sim::CollisionFilter& full_filter() const { return full_; }

  const std::vector<std::pair<std::string, std::string>>& self_pairs() const { return self_pairs_; }
  const std::vector<std::pair<std::string, std::string>>& dropped_self_pairs() const { return dropped_; }
  long long checks() const { return checks_; }
  const robot::RobotModel& model() const { return model_; }
  sim::World& world() { return world_; }

 private:
  const robot::RobotModel& model_;
  sim::World& world_;
  std::vector<std::pair<std::string, std::string>> self_pairs_, dropped_;
  sim::CollisionFilter full_;
  long long checks_ = 0;
};

}  // namespace pushtamp::motion
