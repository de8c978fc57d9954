#pragma once

// the bin-picking tamp solver: Solver::solve(scene, time_limit) gives a plan of pick/place steps
// (grasps, poses, trajectories) or a verdict, with statistics. SolveSession steps it.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "engine/motion/motion_config.h"
#include "engine/pddl/ast.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene.h"
#include "engine/tamp/bin_picking.h"
#include "engine/tamp/stream.h"
#include "engine/tamp/stream_solver.h"

namespace pushtamp::tamp {

// one pick or place. every step starts and ends at home:
// pick: to (home -> above, empty hand), approach (above -> grasp), attach, approach reversed,
//       back reversed (back is home -> above holding the block)
// place: to (home -> above holding), approach, detach, approach reversed, back reversed (empty hand)
struct PlanStep {
  std::string action;  // "pick" | "place"
  std::string block;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // the block's pose picked from / placed at
  Eigen::Isometry3d X_TB = Eigen::Isometry3d::Identity();  // the grasp: the block in the tool frame
  double finger_m = 0.0;
  Eigen::VectorXd q_above;
  std::vector<Eigen::VectorXd> to, approach, back;
  // a pick's way up from the grasp when it slides the cube off a pressed neighbour first (the
  // grasp's peel, TampConfig::lift_press_gap_m); empty: the approach reversed
  std::vector<Eigen::VectorXd> lift;
};

// the path a pick lifts the cube along (lift, or the approach reversed); a place's retreat is
// always its approach reversed
std::vector<Eigen::VectorXd> LiftPath(const PlanStep& step);

struct SolveResult {
  Status status = Status::FAILED;
  std::vector<PlanStep> steps;
  std::vector<std::string> pddl_plan;  // the plan's actions over object names
  Statistics stats;
  Algorithm algorithm = Algorithm::kAdaptive;
  Eigen::VectorXd home;
  std::vector<std::string> notes;  // why blocks had no grasp (BinPickingStreams::notes)
  bool solved() const { return status == Status::SOLVED; }
};

// the domain and stream files, parsed once
struct BinPickingFiles {
  pddl::Domain domain;
  StreamFile streams;
  static BinPickingFiles Load(const std::filesystem::path& domain_file, const std::filesystem::path& stream_file);
  static BinPickingFiles LoadDefault();  // assets/pddl/bin_picking/{domain,stream}.pddl
};

// one solve as a stepping object: initialize(), step() until not IN_PROGRESS, result()
class SolveSession {
 public:
  SolveSession(const robot::RobotModel& model, const BinPickingFiles& files, const TampConfig& config,
               const motion::MotionConfig& motion, const scene::Scene& scene, Algorithm algorithm, double time_limit_s,
               double work_limit = 0.0);
  // starts the clock; an ompl fallback is capped by the solve's deadline
  Status initialize();
  Status step() { return solver_->step(); }
  const StreamSolver& solver() const { return *solver_; }
  SolveResult result() const;

 private:
  BinPickingStreams streams_;
  StreamRegistry registry_;
  std::unique_ptr<StreamSolver> solver_;
  Algorithm algorithm_;
  double time_limit_s_ = 0;
};

class Solver {
 public:
  // loads the robot, the default pddl files, tamp.json and motion.json
  Solver();
  Solver(const robot::RobotModel& model, BinPickingFiles files, TampConfig config, motion::MotionConfig motion);

  // time_limit_s caps the solve on the wall clock; work_limit (0: none) is a counted budget
  // (AlgorithmOptions), the one to use where the verdict must not depend on the machine's load
  SolveResult solve(const scene::Scene& scene, double time_limit_s) const { return solve(scene, time_limit_s, default_algorithm()); }
  SolveResult solve(const scene::Scene& scene, double time_limit_s, Algorithm algorithm, double work_limit = 0.0) const;
  std::unique_ptr<SolveSession> start(const scene::Scene& scene, double time_limit_s, Algorithm algorithm,
                                      double work_limit = 0.0) const;

  const TampConfig& config() const { return config_; }
  const robot::RobotModel& model() const { return *model_; }
  Algorithm default_algorithm() const { return AlgorithmByName(config_.algorithm); }

 private:
  std::shared_ptr<const robot::RobotModel> owned_model_;
  const robot::RobotModel* model_;
  BinPickingFiles files_;
  TampConfig config_;
  motion::MotionConfig motion_;
};

nlohmann::json ToJson(const SolveResult& result, bool with_paths);
nlohmann::json StatsJson(const Statistics& stats);

}  // namespace pushtamp::tamp
