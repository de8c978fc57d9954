#pragma once

// teleoperation of the robot in a bullet world: joint jogs (clamped to the urdf limits), cartesian
// tool jogs through ik (translation and yaw about world z, the hand kept as it points), the
// gripper, grasp and release of a cube, and a manual push on the grid. the arm is moved as
// kinematic bodies over simulated steps, so cubes and walls react to it. the world only advances
// inside these calls: the same calls on the same start state give the same state (see Snapshot).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "engine/robot/inverse_kinematics.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene.h"
#include "engine/sim/world.h"
#include "engine/teleop/snapshot.h"

namespace pushtamp::push {
class PushExecutor;
struct PushAction;
struct PushResult;
}  // namespace pushtamp::push

namespace pushtamp::teleop {

struct TeleopOptions {
  // joint speed of every move, as a fraction of each joint's urdf velocity limit
  double speed_fraction = 0.5;
  // simulated steps after every move, so what the arm set moving goes on moving a little
  int settle_steps = 0;
  // a cartesian jog is refused when ik would move any joint more than this (a jump to another
  // branch); the seed is the current configuration and ik makes no random restarts
  double max_ik_joint_step_rad = 0.5;
  // a cube counts as between the fingers when the pads overlap it by at least this across
  // (tool x) and down (tool z)
  double min_pad_overlap_m = 0.005;
  // Release opens the fingers to this opening (each finger from the centre)
  double open_finger_m = 0.04;
  // simulated seconds a released cube gets to come to rest
  double release_settle_s = 1.0;
  robot::IkOptions ik;
  TeleopOptions() {
    ik.max_attempts = 1;
    ik.max_iterations = 100;
  }
};

// what one call did
struct MoveResult {
  bool ok = false;
  std::string reason;  // why not, when !ok
  int steps = 0;       // simulated steps taken
};

class Teleop {
 public:
  // a world from the scene with the robot at the scene's start configuration
  Teleop(const robot::RobotModel& model, const scene::Scene& scene, const TeleopOptions& options = {});
  // a world from a snapshot (the held block attached where the snapshot has it)
  Teleop(const robot::RobotModel& model, const Snapshot& snapshot, const TeleopOptions& options = {});
  ~Teleop();
  Teleop(const Teleop&) = delete;
  Teleop& operator=(const Teleop&) = delete;

  // arm joint i (0-based along the arm chain) by delta_rad, clamped to its limits; ok when it moved
  MoveResult JogJoint(int arm_joint, double delta_rad);
  // the tool by (dx, dy, dz) in world and by dyaw about world z, its orientation otherwise kept
  MoveResult JogTool(const Eigen::Vector3d& dp_W, double dyaw_rad);
  // the arm to q_arm (7 values, clamped) in one joint-space move
  MoveResult MoveArmTo(const Eigen::VectorXd& q_arm);
  // the fingers to an opening (each finger from the centre, clamped to the joint's limits); while
  // closing they stop where they touch a cube between them
  MoveResult SetGripper(double finger_m);
  MoveResult Open() { return SetGripper(options_.open_finger_m); }
  MoveResult Close() { return SetGripper(0.0); }
  // closes on the cube between the fingers and attaches it to the hand; fails (and moves nothing)
  // when no cube is between them or one is already held
  MoveResult Grasp();
  // detaches the held cube, opens the fingers and lets the cube settle
  MoveResult Release();
  // simulated steps with the arm still
  MoveResult Wait(int steps);
  // a push on the grid from start to end cell, planned and run by the executor in its own world;
  // this world is then rebuilt from the scene the push left. fails while a cube is held.
  MoveResult Push(push::PushExecutor& executor, const push::PushAction& action, push::PushResult* result = nullptr);

  // the cube between the fingers now, if any
  std::optional<std::string> CubeBetweenFingers() const;

  // the current state; Rebase() rebuilds the world from it so what follows depends only on it
  Snapshot State() const;
  void Rebase();
  // a fresh world at a state (an action done elsewhere, as the hybrid planner's execution)
  void Reset(const Snapshot& snapshot);

  const robot::RobotModel& model() const { return model_; }
  const TeleopOptions& options() const { return options_; }
  const Eigen::VectorXd& q() const { return q_; }
  Eigen::VectorXd q_arm() const { return model_.ArmPositions(q_); }
  double finger_m() const { return model_.finger >= 0 ? q_[model_.finger] : 0.0; }
  Eigen::Isometry3d ToolPose() const { return model_.ToolPose(q_); }
  const std::optional<Held>& held() const { return held_; }
  double time_s() const { return time_s_; }
  sim::World& world() { return *world_; }
  const sim::World& world() const { return *world_; }
  // the scene as simulated now
  scene::Scene Scene() const;

 private:
  void Build(const Snapshot& snapshot);
  // joint-space move to q_full over as many steps as the speed limit needs
  MoveResult MoveTo(const Eigen::VectorXd& q_full);
  // the finger opening at which the pads touch `block`, if it lies between them
  std::optional<double> ContactOpening(const scene::Box& block) const;

  const robot::RobotModel& model_;
  TeleopOptions options_;
  robot::InverseKinematics ik_;
  scene::Scene scene_;  // static parts and the start poses; blocks read back on demand
  std::unique_ptr<sim::World> world_;
  Eigen::VectorXd q_;
  std::optional<Held> held_;
  double time_s_ = 0.0;
  bool stepped_ = false;  // false until the world built from scene_ has been stepped
  // the finger pad (collision box of the finger link) in the tool frame with the fingers closed
  Eigen::Vector3d pad_half_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pad_centre_T_ = Eigen::Vector3d::Zero();
};

}  // namespace pushtamp::teleop
