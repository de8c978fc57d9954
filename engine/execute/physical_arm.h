#pragma once

// the panda as bullet runs it: the arm's joint motors follow timed paths within the published
// limits, the hand's two fingers close with its force until the pads stop, a cube is held only by
// the pads' friction. every step is watched: tracking error, unplanned contacts (no depth
// allowance beyond bullet's margin), slip and drops of the held cube, neighbours moved. the first
// failure stops the motion (a real robot stops too); tamp::ExecutePlan, the pushes and the ros
// sim robot run on this
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/execute/execute_config.h"
#include "engine/execute/failure.h"
#include "engine/execute/trace.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene.h"
#include "engine/sim/world.h"

namespace pushtamp::execute {

class PhysicalArm {
 public:
  // the scene's bodies and the robot at rest at q_start (the tree's full positions)
  PhysicalArm(const robot::RobotModel& model, const scene::Scene& scene, const ExecuteConfig& config,
              const Eigen::VectorXd& q_start);
  // with the world's options (robot_dynamics and the pads' friction are set here)
  PhysicalArm(const robot::RobotModel& model, const scene::Scene& scene, const ExecuteConfig& config,
              const Eigen::VectorXd& q_start, sim::WorldOptions options);
  ~PhysicalArm();
  PhysicalArm(const PhysicalArm&) = delete;
  PhysicalArm& operator=(const PhysicalArm&) = delete;

  // the cube the hand is about to grasp, holds or has just released: the hand and the pads may
  // touch it ("" for none). a cube released stays watched until the target changes: if it moves
  // beyond the neighbour tolerance (dragged by a pad, lifted with the hand) the release failed
  // (a contact rule: off with set_watch_contacts(false), as for the teleop)
  void set_target(const std::string& block);
  // the held cube may rest on the plate's top face (the end of a place)
  void set_placing(bool placing) { placing_ = placing; }
  // the contact rules on (default) or off (a push touches cubes by design)
  void set_watch_contacts(bool watch) { watch_contacts_ = watch; }
  // > 0: a force limit failure when the contacts on the robot sum to more (N)
  void set_force_limit_n(double force_n) { force_limit_n_ = force_n; }
  // poses of every cube but the target, to compare against at CheckNeighbours
  void WatchNeighbours();

  // follows a joint path timed within the limits (velocity and acceleration scaled by the config);
  // the finger entry of the path is ignored (the hand keeps its command). phase names the motion
  // in failures. false once anything failed
  bool Move(const std::vector<Eigen::VectorXd>& path, const std::string& phase);
  // the same at another fraction of the velocity limits (an approach to a grasp or a placement
  // runs at config().approach_velocity_scale)
  bool Move(const std::vector<Eigen::VectorXd>& path, const std::string& phase, double velocity_scale);
  // closes the fingers at the hand's speed with its grasp force until they stop; grasp missed when
  // they closed past the cube's width or the cube is not between the pads
  bool Grasp(const std::string& block, const std::string& phase);
  // a cube already between the pads (a world rebuilt while holding it): the hand's motor commanded
  // closed with its grasp force and the grip built up with the arm still, then held as after a
  // Grasp; grasp missed as there
  bool Hold(const std::string& block, const std::string& phase);
  // opens the fingers to opening_m (per finger)
  bool Release(double opening_m, const std::string& phase);
  // a cube watched by WatchNeighbours moved beyond the neighbour tolerance
  bool CheckNeighbours(const std::string& phase);
  // physics with the arm holding still, then the scene as bullet has it
  void Settle();
  // the same for at most max_time_s, until the cubes and walls are still
  sim::SettleResult Settle(double max_time_s);
  // the robot's error recovery: the failures cleared, the arm commanded to hold where it stopped
  // (the hand keeps its command); a dropped cube is no longer held, one that slipped is held where
  // it is now. a teleoperator goes on after a failure, a plan does not (tamp::ExecutePlan)
  void Recover();
  void ReadBack(scene::Scene& scene) const;

  // records every step from now on into a trace at rate_hz of simulated time (a frame now first)
  void StartTrace(double rate_hz);
  // the plan step the frames recorded from now on belong to (-1: none)
  void set_trace_action(int action) { trace_action_ = action; }
  // the trace so far, ended with a frame of the world now and the first failure marked; none when
  // StartTrace was not called. once: recording stops
  std::optional<ExecutionTrace> TakeTrace();

  bool failed() const { return !failures_.empty(); }
  const std::vector<FailureEvent>& failures() const { return failures_; }
  const std::string& held() const { return held_; }
  double simulated_s() const;
  double max_tracking_error_rad() const { return max_tracking_error_rad_; }
  double max_torque_fraction() const { return max_torque_fraction_; }  // of the arm's torque limits
  int steps() const { return steps_; }
  double finger_opening_m() const;  // the finger joint's position (per finger), measured
  double pad_gap_m() const;         // between the two fingers' frames along the closing axis, measured
  const Eigen::VectorXd& commanded() const { return q_cmd_; }
  sim::World& world() { return *world_; }
  const sim::World& world() const { return *world_; }
  const robot::RobotModel& model() const { return model_; }
  const ExecuteConfig& config() const { return config_; }

  // where the hand's motor drives the fingers (per finger, m): a robot commanded from outside (the
  // ros sim robot) opens and closes the hand this way; Grasp and Release set it too
  void set_finger_goal(double opening_m);
  // one step holding the last command, unwatched (a robot stopped by a failure stays where it is)
  void StepHolding();
  // one simulation step toward (q_des, v_des) (the finger entries are the hand's), watched
  bool StepTo(const Eigen::VectorXd& q_des, const Eigen::VectorXd& v_des, const std::string& phase);
 private:
  void Fail(Failure kind, const std::string& what);
  void Trace(const std::string& phase) {
    if (trace_) trace_->Sample(*world_, phase, trace_action_);
  }
  enum class BodyKind { kFloor, kWall, kBlock, kPlate, kRobot, kGripper };
  BodyKind KindOf(const std::string& body) const;
  void WatchContacts(const std::string& phase);
  void WatchRise();
  bool TakeHold(const std::string& block, double width_m, const std::string& phase);
  void WatchHeld(const std::string& phase);
  // the cube the hand let go must stay where it was let go (within the neighbour tolerance)
  void WatchReleased(const std::string& phase);
  void WatchForce(const std::string& phase);
  Eigen::Isometry3d ToolPose() const;
  double BlockWidthAcrossPads(const std::string& block) const;

  const robot::RobotModel& model_;
  ExecuteConfig config_;
  scene::Scene scene_;
  std::unique_ptr<sim::World> world_;
  std::map<std::string, BodyKind> kinds_;
  std::vector<std::string> finger_links_;
  Eigen::VectorXd q_cmd_;  // the last commanded configuration (the finger entry: the hand's command)
  double finger_goal_m_ = 0.0;
  Eigen::VectorXd motor_effort_;  // per position: the motors' limits (the arm's torques, the hand's force)
  std::string target_, held_;
  Eigen::Isometry3d X_TB_held_ = Eigen::Isometry3d::Identity();
  std::string released_;  // the cube last let go, watched until the target changes
  Eigen::Isometry3d X_W_released_ = Eigen::Isometry3d::Identity();
  bool placing_ = false;
  double held_start_z_m_ = 0.0, held_height_m_ = 0.0;
  bool settled_in_hand_ = false;  // the held cube has left its supports and settled in the pads
  int free_steps_ = 0;
  std::set<std::pair<std::string, std::string>> grandfathered_;  // held cube's contacts at the grasp
  std::map<std::string, Eigen::Isometry3d> watched_;
  std::vector<FailureEvent> failures_;
  double max_tracking_error_rad_ = 0.0, max_torque_fraction_ = 0.0;
  int steps_ = 0;
  bool watch_contacts_ = true;
  double force_limit_n_ = 0.0;
  std::deque<double> recent_force_n_;  // the contact force on the robot, the last steps
  std::unique_ptr<TraceRecorder> trace_;  // null unless StartTrace
  int trace_action_ = -1;
  std::string last_phase_;  // what StepHolding's frames are named after
};

}  // namespace pushtamp::execute
