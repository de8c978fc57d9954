#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/robot/kinematic_tree.h"
#include "engine/scene/scene.h"

namespace pushtamp::sim {

struct WorldOptions {
  double time_step_s = 1.0 / 240.0;  // fixed rate
  int solver_iterations = 20;
  double collision_margin_m = 0.001;  // bullet's default 4 cm would round 5 cm cubes
  double gravity_mps2 = 9.81;
  // bodies interpenetrating deeper than this are pushed apart by split impulse, which moves them
  // without giving them velocity; shallower ones by the contact's velocity (bullet's baumgarte
  // term, which sets them moving). bullet's default is 0.04 m; 0: split impulse for every depth
  double split_impulse_depth_m = 0.04;
  // blocks and walls start asleep (bullet's sleeping state): a scene that is at rest stays
  // exactly where it is until something touches it (the robot or a body it set moving), and
  // bodies nothing touches cost no solver time. for settled scenes only: a body that should
  // fall waits for a touch.
  bool start_asleep = false;
  // the robot as one bullet multibody with a motor on every moving joint (engine/execute drives
  // it: DriveRobot), its links dynamic with the urdf's inertials, instead of kinematic links placed
  // by SetRobotPositions / MoveRobotTo. self-collision off (the planner checks it)
  bool robot_dynamics = false;
  double robot_link_friction = 0.5;
  double finger_pad_friction = 1.0;  // bullet multiplies it with the cube's friction
  double finger_pad_torsion_radius_m = 0.01;  // torsional friction of a pad's contact patch
  // a mimic joint (the second finger) is driven after its leader by a motor of this effort (N m or N)
  double mimic_coupling_effort = 500.0;
  // > 0: the fingers' mass instead of the urdf's (15 g). the hand's drive moves them with the
  // inertia of its motor and rack behind them; a 15 g finger squeezing a 1 kg cube is more than
  // bullet's iterative solver holds (the pads gave way on lifting, docs/execute.md)
  double finger_mass_kg = 0.2;
};

// World::Settle's default: every block and wall slower than this is at rest
inline constexpr double kSettleSpeedTolerance_mps = 1e-3;

// a contact or near-contact between two named bodies; distance < 0 means interpenetration
struct Contact {
  std::string body_a, body_b;
  double distance_m = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double normal_force_n = 0.0;  // StepContacts: the pair's contact force over the last step
  int points = 0;               // StepContacts: the pair's contact points
};

struct SettleResult {
  double simulated_s = 0.0;
  double max_speed_mps = 0.0;  // largest block or wall speed when it stopped
  bool settled = false;        // every speed fell below the tolerance
};

struct RayHit {
  std::string body;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

// which robot contacts count in a collision query; made once by World::MakeCollisionFilter
struct CollisionFilter {
  std::vector<char> ignored_body;              // per body: contacts with it never count
  std::vector<char> skipped_link;              // per body: this robot link is not checked against the world
  std::vector<std::pair<int, int>> self_pairs; // robot body pairs checked against each other
  double max_distance_m = 0.0;                 // a contact counts when closer than this
};

// a bullet world built from a scene: floor plane, four movable walls, blocks (boxes, cylinders,
// meshes as convex hulls: docs/objects.md), a static plate,
// and (optionally) the robot's links as kinematic bodies that follow a joint configuration.
// body names: "floor", the scene's wall/block/plate names, and the robot's link names.
class World {
 public:
  World(const scene::Scene& scene, const robot::KinematicTree* robot, const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // place the robot's kinematic links at configuration q (the tree's full position vector) at
  // once, with zero velocity: for queries and for moves that do not touch anything
  void SetRobotPositions(const Eigen::VectorXd& q);
  // move the links to q over the next Step(): bullet gives them the velocity of that motion, so
  // they push what they meet
  void MoveRobotTo(const Eigen::VectorXd& q);
  const Eigen::VectorXd& robot_positions() const;

  // the dynamic robot (options.robot_dynamics; these throw without it):
  // motor targets per robot position (the tree's q, velocities in the same order); each motor
  // applies at most its effort limit (N m or N), a mimic joint's motor follows its leader's target
  void DriveRobot(const Eigen::VectorXd& q_target, const Eigen::VectorXd& v_target);
  // effort limits per robot position (default: the urdf's); gains of bullet's joint motor: the
  // velocity it asks for is v_target * velocity_gain + position_gain * (q_target - q) / dt
  void SetDriveLimits(const Eigen::VectorXd& max_effort);
  void SetDriveGains(double position_gain, double velocity_gain);
  // the fastest each position's motor may drive it (rad/s or m/s, per robot position): bullet's
  // motor asks for no more (a finger closing on a stop presses with its effort limit instead)
  void SetDriveSpeedLimits(const Eigen::VectorXd& max_speed);
  Eigen::VectorXd robot_velocities() const;
  // the effort each position's motor applied over the last step (N m or N)
  Eigen::VectorXd RobotEfforts() const;
  // the finger pads' friction anchors (on from the start: a held cube does not creep out of the
  // hand); off while the hand lets a cube go, so no anchored contact point drags it along a pad
  void SetFingerPadAnchors(bool on);
  bool robot_dynamic() const;

  // a held block: the block becomes kinematic and follows robot link `link` at X_LB (the block in
  // the link frame) in SetRobotPositions / MoveRobotTo; it is checked as part of the robot against
  // the world, and its contacts with the gripper (the links rigidly joined to `link` or to the last
  // moving joint above it, and everything below) are ignored. Detach makes it dynamic again where it
  // is. throws for an unknown block or link, a body that is not a block, or attaching twice.
  void Attach(const std::string& block, const std::string& link, const Eigen::Isometry3d& X_LB);
  void Detach(const std::string& block);
  bool IsAttached(const std::string& block) const;

  void Step(int steps = 1);
  double time_s() const;
  const WorldOptions& options() const;

  // step until every block and wall moves slower than the tolerance, or max_time_s passes
  SettleResult Settle(double max_time_s = 2.0, double speed_tolerance_mps = kSettleSpeedTolerance_mps);
  // the same, calling after_step after each step (a trace samples the world there)
  SettleResult Settle(double max_time_s, double speed_tolerance_mps, const std::function<void()>& after_step);
  // the fastest any point of a block or wall moves now (|v| + |omega| * half-diagonal), m/s
  double FastestBodySpeed() const;

  // write the simulated block and wall poses back into the scene
  void ReadBack(scene::Scene& scene) const;
  Eigen::Isometry3d BodyPose(const std::string& name) const;  // throws for an unknown name

  // robot links against every non-robot body (self-collision is not checked here); the floor
  // under the robot's base link is ignored
  std::vector<Contact> RobotContacts(double max_distance_m = 0.0);
  std::vector<Contact> RobotContactsAt(const Eigen::VectorXd& q);

  // a filter from body names: bodies to ignore, robot links not to check against the world, and
  // robot link pairs to check against each other; throws for an unknown name
  CollisionFilter MakeCollisionFilter(const std::vector<std::string>& ignore_bodies,
                                      const std::vector<std::string>& skip_links,
                                      const std::vector<std::pair<std::string, std::string>>& self_pairs,
                                      double max_distance_m = 0.0) const;
  // robot contacts that pass the filter, world and self; the Collision form stops at the first
  std::vector<Contact> RobotContacts(const CollisionFilter& filter);
  bool RobotInCollision(const CollisionFilter& filter);
  // names of the robot links that have collision geometry
  std::vector<std::string> robot_link_bodies() const;

  // every pair of non-robot bodies closer than max_distance_m (penetration when negative)
  std::vector<Contact> Contacts(double max_distance_m = 0.0);
  // every pair (robot links and held blocks included) in contact during the last Step, from
  // bullet's contact manifolds as the solver used them (nothing recomputed): the deepest point
  // closer than max_distance_m and the pair's total normal force
  std::vector<Contact> StepContacts(double max_distance_m = 0.0) const;

  // the first body a ray meets between two points, if any
  std::optional<RayHit> RayCast(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const;

  std::vector<std::string> body_names() const;
  // how many convex shapes bullet gives a body: 1 for a box, a cylinder or a convex mesh; a
  // mesh's parts for one of several (a robot link: its primitives); throws for an unknown name
  int ConvexParts(const std::string& name) const;

  // bullet's state, opaque outside world.cpp
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushtamp::sim
