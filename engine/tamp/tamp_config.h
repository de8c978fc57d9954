#pragma once

// the solver's settings (assets/config/tamp.json, tamp-reference.json) and their loader, apart from
// the streams and solvers so that the loader builds (and is fuzzed, tests/fuzz) with pddl alone
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace pushtamp::tamp {

enum class Algorithm { kAdaptive, kIncremental };
Algorithm AlgorithmByName(const std::string& name);  // "adaptive" | "incremental"; throws otherwise
const char* ToString(Algorithm a);

// solver settings; assets/config/tamp.json holds the defaults
struct TampConfig {
  std::string algorithm = "adaptive";
  double time_limit_s = 20.0;
  std::string search = "lazy-ff";
  double search_sample_ratio = 1.0;
  int initial_complexity = 4;
  std::vector<std::string> eager_streams;
  bool negate_tests = true;  // adaptive: plan over failed tests (AlgorithmOptions::negate_tests)
  double finger_margin_m = 0.005;       // each finger opens to half the cube edge plus this
  double tcp_above_centre_m = 0.0;      // grasp height of the tool centre over the cube centre
  double approach_height_m = 0.10;      // the approach configuration this far above the grasp
  double finger_clearance_m = 0.002;    // finger footprints keep this far from other cubes and walls
  double obstacle_height_m = 0.05;      // gripper shapes lower than this in a grasp are footprint-checked
  Eigen::Vector2d placement_pitch_m{0.075, 0.10};  // plate slots (x, y): wide enough in y for the fingers
  // false: block i of n takes slots i, i + n, ...; true: those first, then every other slot
  bool placement_all_slots = false;
  double placement_drop_m = 0.001;      // placed cubes are released this high above the plate
  double placement_margin_m = 0.005;    // placed footprints stay this far inside the plate's edge
  // top grasps: k * 90 deg (+ each yaw offset) about the cube's z, the tool moved along the face
  // it does not squeeze by each offset; the first entries of both lists come first
  std::vector<double> grasp_offsets_m{0.0};
  std::vector<double> grasp_yaw_offsets_rad{0.0};
  // beyond the four centred grasps, a grasp is dropped when its fingers meet a wall at the cube's
  // initial pose, or when an earlier grasp of the same hand turn (k) that has ik there meets a
  // subset of the cubes it meets (docs/tamp.md: dominated grasps)
  bool grasp_prune_dominated = false;
  // a hand turned from the cube's faces turns the cube while closing: the cube's footprints over
  // the turn and the pads' travel from the open width to the faces keep this far from the other
  // cubes and the walls (docs/tamp.md: the physics' contact margin plus pose error)
  double grasp_sweep_clearance_m = 0.001;
  // grasps with less of a pad on the squeezed face (along the face) are not sampled
  double min_pad_overlap_m = 0.015;
  // the hand tilts with a tilted cube (its grasps are in the cube's frame); a cube tilted more than
  // this from lying flat gets no grasp, and the solve's notes say so
  double max_grasp_tilt_rad = 0.3;
  // a cube lifted straight drags up a neighbour it presses on (the arm's tracking error of about
  // 0.2 mm pushes it into the neighbour's face, and cube-on-cube friction does the rest; docs/tamp.md):
  // a pick needs every cube beside the cube at least lift_press_gap_m away when the lift starts,
  // which a grasp meets by sliding the cube peel_distance_m away from its pressed neighbours first
  // (the grasp's peel, tested against the other cubes and the walls). 0 turns the rule off
  double lift_press_gap_m = 0.0005;
  double peel_distance_m = 0.002;
  // the support test: a cube whose centre is not over where it touches the floor and the cubes
  // under it (at least support_margin_m inside) is held up by a cube beside it (scene/support.h),
  // and no cube it touches is picked while it is still in the bin (it would fall: docs/tamp.md)
  bool support_test = true;
  double support_margin_m = 0.002;
  int ik_attempts = 20;
  unsigned ik_seed = 1;
  // ik solutions per (pose, grasp), one per call: the first seeded at home, the others from
  // seeded random starts, kept when some joint differs by more than ik_distinct_rad from each earlier one
  int ik_solutions = 1;
  double ik_distinct_rad = 0.3;
  double cartesian_step_m = 0.02;
  double motion_resolution_rad = 0.05;
  // ompl fallback: stops after this many validity checks (deterministic); the solve's time limit
  // is only a cap on it, and a solve that reaches the cap ends TIMEOUT
  long long motion_max_checks = 4000;
  // after the straight segment and ompl with the cubes ignored: ompl with every other cube at its
  // initial pose as an obstacle (a motion that a cube blocks is routed around it)
  bool motion_avoid_cubes = false;
  double trajectory_check_resolution_rad = 0.05;
  double trajectory_margin_m = 0.005;
};

TampConfig LoadTampConfig(const std::filesystem::path& path);
TampConfig DefaultTampConfig();    // assets/config/tamp.json
TampConfig ReferenceTampConfig();  // assets/config/tamp-reference.json: richer samplers, slow

}  // namespace pushtamp::tamp
