#pragma once

// the bin-picking streams (assets/pddl/bin_picking/stream.pddl) bound to geometry: placements on the
// plate, top grasps, ik with a straight approach, ompl motions from home, and collision tests.
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/motion/motion_planner.h"
#include "engine/motion/robot_collision_checker.h"
#include "engine/robot/inverse_kinematics.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene.h"
#include "engine/sim/world.h"
#include "engine/tamp/grasp_sweep.h"
#include "engine/tamp/stream.h"
#include "engine/tamp/stream_solver.h"
#include "engine/tamp/tamp_config.h"

namespace pushtamp::tamp {

AlgorithmOptions MakeAlgorithmOptions(const TampConfig& config, Algorithm algorithm, double time_limit_s);

// a box in world (for footprint tests)
scene::Box BoxAt(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X_WB, const std::string& name = "");

namespace internal {
// what bin_picking.cpp and bin_picking_grasps.cpp share: a value made shared, a box's world aabb
ValuePtr MakeValue(Value v);
std::pair<Eigen::Vector3d, Eigen::Vector3d> BoxAabb(const Eigen::Vector3d& size_m, const Eigen::Isometry3d& X);
}  // namespace internal

// the streams of one scene: owns a bullet world of the scene (for ik and motion checks) and the
// values of blocks, the plate and the initial poses
class BinPickingStreams {
 public:
  BinPickingStreams(const robot::RobotModel& model, const scene::Scene& scene, const TampConfig& config,
                    const motion::MotionConfig& motion);
  ~BinPickingStreams();

  StreamRegistry Registry();
  StreamProblem Problem() const;
  // the home configuration (the scene's start with the fingers open to the grasp width)
  const Eigen::VectorXd& home() const { return home_; }
  // why blocks got no grasp at all (a cube tilted beyond max_grasp_tilt_rad), one line a block
  const std::vector<std::string>& notes() const { return notes_; }
  double finger_opening_m() const { return finger_m_; }

  // the gripper shapes that reach below the obstacle height in a grasp, as boxes in world
  std::vector<scene::Box> FingerBoxes(const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_TB) const;
  // the hand's shapes above them, as boxes in world
  std::vector<scene::Box> HandBoxes(const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_TB) const;
  // the top grasps of a cube at yaw k * pi / 2, k = 0..3 (both face axes, both hand yaws): X_TB
  std::vector<Eigen::Isometry3d> TopGrasps() const;
  // the finger pads (the gripper shapes above) in the tool frame at the open width
  const std::vector<PadBox>& pads() const { return gripper_; }
  // the fingers of grasp X_TB of cube `block` at X_WB clear the obstacle's footprint: open (within
  // finger_clearance_m) and closing, the pads' travel and the cube turned into line with the hand
  // (within grasp_sweep_clearance_m; grasp_sweep.h). the approach test and the wall tests use it
  bool GraspClears(int block, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_TB,
                   const scene::Box& obstacle) const;
  // the pads hold at least min_pad_overlap_m of the squeezed face of cube `block` (grasp_sweep.h);
  // the grasp stream leaves the other grasps out
  bool PadsOnFace(int block, const Eigen::Isometry3d& X_TB) const;
  // the solve's deadline: an ompl fallback is capped by it (the solver then reports TIMEOUT)
  void set_deadline(std::chrono::steady_clock::time_point t) { deadline_ = t; }
  // robot (and held block) world aabbs along a path, and a cube at X_WB against them
  void Sweep(const Value& traj) const;
  bool TrajectoryClears(const Value& traj, const Eigen::Isometry3d& X_WB) const;

 private:
  std::vector<ValuePtr> PlacementsFor(int block) const;
  // a grasp's footprints at a pose, made once for many obstacles: the open fingers and the closing sweep
  struct GraspFootprints {
    std::vector<scene::Box> fingers;
    GraspSweep sweep;
    double fingers_bottom_z_m = 0.0;  // the lowest point of the footprint-checked gripper shapes
    double cube_bottom_z_m = 0.0;     // the lowest point of the grasped cube
    double cube_top_z_m = 0.0;
    // the hand above the fingers and its lowest point: a cube on another reaches it
    std::vector<scene::Box> hand;
    double hand_bottom_z_m = 0.0;
    // a pick under the lift rule (TampConfig::lift_press_gap_m): the cube where the lift starts
    // (after the grasp's peel) and the fingers there (none without a peel)
    bool lift_rule = false;
    scene::Box cube_at, cube_lifted;
    std::vector<scene::Box> fingers_peeled, hand_peeled;
  };
  // pick: at the cube's initial pose (the lift rule and the grasp's peel apply there)
  GraspFootprints FootprintsOf(int block, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_TB,
                               const Eigen::Vector2d& peel_B_m = Eigen::Vector2d::Zero(), bool pick = false) const;
  // obstacle_is_cube: the lift rule keeps cubes lift_press_gap_m away; a wall only meets a peel
  bool Clears(const GraspFootprints& f, const scene::Box& obstacle, bool obstacle_is_cube = true) const;
  // the peels a pick of the block may take, in its frame (TampConfig::peel_distance_m long): none
  // (one zero entry) when no cube presses on it at the initial poses or the rule is off; else the
  // direction that opens the gap to the most pressed cubes, and one that opens it to a pressed cube
  // the first does not (a cube between two gets free of one once the other is gone)
  std::vector<Eigen::Vector2d> PeelsOf(int block) const;
  // the peel's offset in world at a pose
  static Eigen::Vector2d PeelInWorld(const Eigen::Isometry3d& X_WB, const Eigen::Vector2d& peel_B_m);
  bool AtInitialPose(const Value& pose) const;
  // true when `block` may hold `other` up at their initial poses (the support test)
  bool HoldsUp(int block, int other) const;
  // the grasps of a block in batches: the four centred ones, the other offsets, the other yaws;
  // with grasp_prune_dominated the dominated grasps are left out
  std::unique_ptr<Generator> GraspGenerator(const ValuePtr& block);
  // the k-th ik solution of (pose, grasp) with its approach, or nothing; earlier: the solutions so far
  std::vector<std::vector<ValuePtr>> InverseKinematics(const Value& pose, const Value& grasp, int k,
                                                       std::vector<Eigen::VectorXd>& earlier);
  enum class MotionTry { kStraight, kOmpl, kOmplAroundCubes };
  // home -> conf (holding held_block in grasp when given): the straight segment (cubes ignored),
  // ompl with the cubes ignored, or ompl with the other cubes as obstacles (nothing when that is straight)
  std::vector<std::vector<ValuePtr>> PlanMotion(const Value* held_block, const Value* grasp, const ValuePtr& conf,
                                                MotionTry how);
  std::unique_ptr<Generator> MotionGenerator(ValuePtr held_block, ValuePtr grasp, ValuePtr conf);

  const robot::RobotModel& model_;
  scene::Scene scene_;
  TampConfig config_;
  std::vector<std::string> notes_;
  motion::MotionConfig motion_;
  double finger_m_ = 0.0;
  Eigen::VectorXd home_;
  robot::InverseKinematics ik_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<motion::RobotCollisionChecker> checker_;
  std::unique_ptr<motion::MotionPlanner> planner_;
  sim::CollisionFilter static_filter_;  // every cube ignored: walls, plate, floor and self
  std::vector<sim::CollisionFilter> held_filter_;  // per held block: the other cubes ignored
  std::vector<sim::CollisionFilter> held_only_;    // the same, only the held cube queried
  sim::CollisionFilter cubes_filter_;              // every cube an obstacle (a held one is attached)
  // the first ik solution of (pose, grasp), when the grasp sampler already asked for it, and the
  // configuration it adds to the earlier solutions
  struct FirstIk {
    std::vector<std::vector<ValuePtr>> result;
    Eigen::VectorXd q_above;
  };
  std::map<std::pair<const Value*, const Value*>, FirstIk> first_ik_;
  // the approach test's footprints per (pose, grasp)
  std::map<std::pair<ValuePtr, ValuePtr>, GraspFootprints> approach_footprints_;
  // whether the arm alone (cubes ignored) clears the straight segment home -> conf
  std::map<ValuePtr, bool> arm_segment_clear_;
  std::vector<PadBox> gripper_;
  std::vector<PadBox> hand_;  // the gripper's other box shapes (the hand), above obstacle_height_m in a grasp
  std::vector<ValuePtr> blocks_, poses_;
  // per block: the cubes that may hold it up at the initial poses (TampConfig::support_test)
  std::vector<std::vector<int>> held_up_by_;
  ValuePtr plate_;
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
};

}  // namespace pushtamp::tamp
