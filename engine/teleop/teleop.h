#pragma once

// teleoperation of the robot in a bullet world: joint jogs (clamped to the urdf limits), cartesian
// tool jogs through ik (translation and yaw about world z, the hand kept as it points), the
// gripper, grasp and release of a cube, and a manual push on the grid. the robot is the physical
// panda of engine/execute (execute::PhysicalArm): every move is a joint path timed within the
// published limits that the motors follow, the hand's motor closes the fingers with its force and
// a cube is held only by the pads' friction. the world only advances inside these calls: the same
// calls on the same start state give the same state (see Snapshot).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "engine/execute/physical_arm.h"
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
  // joint speed of every move, as a fraction of each joint's velocity limit (robot.json, the
  // urdf's); the acceleration is execute.json's fraction of the limits
  double speed_fraction = 0.5;
  // simulated steps after every move with the arm holding still, so what it set moving goes on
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
  // the collision reflex: the contact force on the robot, averaged over 50 ms, that stops a move
  // (force_limit); the hand's own squeeze on the cube between its pads does not count. 0: none.
  // higher than the plans' 20 N (robot.json), which a teleoperated push of one cube passes
  // (docs/record.md)
  double collision_force_n = 60.0;
  robot::IkOptions ik;
  TeleopOptions() {
    ik.max_attempts = 1;
    ik.max_iterations = 100;
  }
};

// what one call did. a failure the physical arm reports (execute/failure.h) is !ok with reason
// "NAME: what" ("tracking_error: ...", "force_limit: ...", "slip: ...", "dropped: ...",
// "grasp_missed: ..."); the robot then recovers where it stopped and takes the next call
struct MoveResult {
  bool ok = false;
  std::string reason;  // why not, when !ok
  int steps = 0;       // simulated steps taken
};

class Teleop {
 public:
  // a world from the scene with the robot at the scene's start configuration
  Teleop(const robot::RobotModel& model, const scene::Scene& scene, const TeleopOptions& options = {});
  // a world from a snapshot; a held block is held by friction: the cube where the scene has it,
  // the fingers at the snapshot's opening, the hand's motor closed with its force for 0.1 s (the
  // grip built up; those steps are not counted in time_s). throws when the fingers cannot hold it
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
  // the fingers to an opening (each finger from the centre, clamped to the joint's limits) at the
  // hand's speed; while closing they stop on whatever they meet (a cube between them is squeezed
  // with the grasp force, but not held: Grasp is)
  MoveResult SetGripper(double finger_m);
  MoveResult Open() { return SetGripper(options_.open_finger_m); }
  MoveResult Close() { return SetGripper(0.0); }
  // closes the fingers with the hand's motor on the cube between them until the pads stop and the
  // grip builds up (execute::PhysicalArm::Grasp); from then on the cube is held by friction alone.
  // refused, moving nothing, when no cube is between the pads (CubeBetweenFingers) or one is
  // held; grasp_missed when the fingers closed past it
  MoveResult Grasp();
  // opens the fingers and lets the cube settle (at most release_settle_s)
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
  // the joints as measured (the snapshot's until the world is stepped); jogs start from the command
  const Eigen::VectorXd& q() const { return q_; }
  // where the motors are commanded to hold the arm (the finger entry: the hand's goal)
  const Eigen::VectorXd& q_commanded() const { return arm_->commanded(); }
  Eigen::VectorXd q_arm() const { return model_.ArmPositions(q_); }
  double finger_m() const { return model_.finger >= 0 ? q_[model_.finger] : 0.0; }
  Eigen::Isometry3d ToolPose() const { return model_.ToolPose(q_); }
  const std::optional<Held>& held() const { return held_; }
  double time_s() const { return time_s_; }
  sim::World& world() { return arm_->world(); }
  const sim::World& world() const { return arm_->world(); }
  const execute::PhysicalArm& arm() const { return *arm_; }
  // the scene as simulated now
  scene::Scene Scene() const;

 private:
  void Build(const Snapshot& snapshot);
  // joint-space move of the arm to q_full's arm entries, timed within the limits
  MoveResult MoveTo(const Eigen::VectorXd& q_full);
  // runs `motion` on the arm: the steps it took, a failure as the result (then the arm recovers)
  template <typename F>
  MoveResult Run(F motion);
  // steps with the arm holding still until the fingers reach the hand's goal or stop
  bool StepFingers(const std::string& phase);
  // the finger opening at which the pads touch `block`, if it lies between them
  std::optional<double> ContactOpening(const scene::Box& block) const;

  const robot::RobotModel& model_;
  TeleopOptions options_;
  robot::InverseKinematics ik_;
  execute::ExecuteConfig config_;  // execute.json's, at speed_fraction of the velocity limits
  scene::Scene scene_;  // static parts and the start poses; blocks read back on demand
  std::unique_ptr<execute::PhysicalArm> arm_;
  Snapshot start_;      // what the world was built from: the state until it is stepped
  Eigen::VectorXd q_;
  std::optional<Held> held_;
  double time_s_ = 0.0;
  bool stepped_ = false;  // false until the world built from scene_ has been stepped
  // the finger pad (collision box of the finger link) in the tool frame with the fingers closed
  Eigen::Vector3d pad_half_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pad_centre_T_ = Eigen::Vector3d::Zero();
};

}  // namespace pushtamp::teleop
