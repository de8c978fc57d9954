#pragma once

// the paper's hybrid planner (fig. 2) as a stepping object: solve; while the scene is unsolvable,
// pushes remain and the budget lasts, ask a pusher for a push, execute it in bullet, observe and
// solve again; then execute the pick-and-place plan in bullet. SOLVED only when the execution
// succeeded (tamp::ExecutionResult::succeeded: every cube on the plate, no collision, no
// problem) within the budget.
#include <chrono>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "engine/common/step_status.h"
#include "engine/hybrid/scene_estimator.h"
#include "engine/pusher/push_episode.h"
#include "engine/pusher/push_oracle.h"
#include "engine/pusher/pusher.h"
#include "engine/tamp/execution.h"
#include "engine/tamp/solver.h"

namespace pushtamp::hybrid {

struct HybridConfig {
  int max_pushes = 10;
  // wall clock for everything: solves, pushes, execution (a cap: TIMEOUT). only the time spent
  // inside initialize() and step() counts, so a caller that pauses between steps (the
  // workstation stepping stage by stage) does not spend it
  double budget_s = 20.0;
  int proposals = 5;       // how many of the pusher's proposals are kept for display
  bool execute = true;     // run the final plan in bullet (false: SOLVED when a plan is found)
  // how: physical or kinematic (engine/execute); unset: assets/config/execute.json's mode
  std::optional<execute::ExecutionMode> execution;
  // > 0: the execution records its trace at this simulated rate (execution()->trace; the
  // studio's run replays it). 0: none (evaluate and the benchmarks pay nothing)
  double trace_rate_hz = 0.0;
};

// what the next step() does
enum class Stage { kSolve, kPropose, kPush, kExecute, kDone };
const char* ToString(Stage stage);

class HybridPlanner {
 public:
  // pusher may be null: the solver alone (it then gets the whole budget for its one solve)
  HybridPlanner(pusher::PushOracle& oracle, pusher::Pusher* pusher, HybridConfig config, uint64_t seed);

  StepStatus initialize(const scene::Scene& scene);
  // called between the solver's steps in the solve stage, so that a caller (the workstation)
  // can show the solver's optimistic plan while it works; returning false abandons the solve
  // and ends the run FAILED ("cancelled during the solve"). none by default
  using SolveWatcher = std::function<bool(const tamp::StreamSolver& solver)>;
  void set_solve_watcher(SolveWatcher watcher) { watcher_ = std::move(watcher); }
  // the clock the budget reads (steady_clock::now by default). for tests: a clock that stands
  // still or jumps makes a budget's end deterministic. the solver's own deadline (the budget left
  // when a solve starts) stays on the real clock
  using Clock = std::function<std::chrono::steady_clock::time_point()>;
  void set_clock(Clock clock) { clock_ = std::move(clock); }
  // what the solver and the pusher plan on: the true scene (none, the default), or the scene the
  // estimator (not owned; e.g. DepthEstimator) makes of it at the start and after every push, while
  // every push and the plan's execution run in the true scene. an estimate that misses a cube or
  // sees one that is not there ends the run FAILED ("perception: ..."). before initialize()
  void set_estimator(SceneEstimator* estimator) { estimator_ = estimator; }
  const SceneEstimator* estimator() const { return estimator_; }
  // one stage: a solve, a proposal, a push, or the plan's execution
  StepStatus step();
  // step() until not IN_PROGRESS
  StepStatus search();

  // closed loop (a real robot): after a push the caller executed, the scene it estimated replaces
  // the simulated outcome (observed again by the oracle, so the next push's validity compares
  // renders with renders); the next solve and proposal use it. only between steps, and only
  // without an estimator (the scene given is both the truth and the belief)
  void Reobserve(const scene::Scene& scene);

  StepStatus status() const { return status_; }
  Stage stage() const { return stage_; }
  // the scene the planner plans on (the estimate, with an estimator), and the one bullet holds;
  // after the execution both are the executed scene
  const scene::Scene& scene() const { return scene_; }
  const scene::Scene& true_scene() const { return truth_; }
  // the estimates against the truth: the run's worst so far (zeros without an estimator), how many
  // were made, and whether the run ended on one that missed a cube or saw one that is not there
  const PoseErrors& pose_errors() const { return pose_errors_; }
  int estimates() const { return estimates_; }
  bool perception_failed() const { return perception_failed_; }
  const perception::Observation& observation() const { return observation_; }
  const std::vector<pusher::EpisodePush>& pushes() const { return pushes_; }
  int invalid_pushes() const;
  const std::vector<pusher::PushProposal>& proposals() const { return proposals_; }
  const std::optional<push::PushAction>& chosen() const { return chosen_; }
  // the last push as executed in bullet (its transit and timed trajectory), if any
  const std::optional<push::PushResult>& last_push() const { return last_push_; }
  // the solver's last result (the plan once solvable) and how many times it was asked
  const tamp::SolveResult& last_solve() const { return last_solve_; }
  int solves() const { return solves_; }
  // the final plan's execution once run (with its trace when config.trace_rate_hz asked for it)
  const std::optional<tamp::ExecutionResult>& execution() const { return execution_; }
  int blocks_on_plate() const { return execution_ ? execution_->blocks_on_plate : 0; }
  // seconds spent inside initialize() and step() so far (what the budget counts)
  double elapsed_s() const;
  // why it ended, readable ("every cube on the plate", "10 pushes and still unsolvable", ...)
  const std::string& outcome() const { return outcome_; }

 private:
  StepStatus Finish(StepStatus status, std::string why);
  double remaining_s() const { return config_.budget_s - elapsed_s(); }
  std::chrono::steady_clock::time_point Now() const;
  // the belief from the truth (the estimator's, or the truth) and its observation; false when the
  // run ended on an incomplete estimate
  bool Believe();

  pusher::PushOracle& oracle_;
  pusher::Pusher* pusher_;
  HybridConfig config_;
  std::mt19937_64 rng_;
  StepStatus status_ = StepStatus::FAILED;
  Stage stage_ = Stage::kDone;
  bool initialized_ = false;
  scene::Scene scene_, truth_;
  SceneEstimator* estimator_ = nullptr;
  PoseErrors pose_errors_;
  int estimates_ = 0;
  bool perception_failed_ = false;
  perception::Observation observation_;
  std::vector<pusher::EpisodePush> pushes_;
  pusher::TriedPushes tried_;
  std::vector<pusher::PushProposal> proposals_;
  std::optional<push::PushAction> chosen_;
  std::optional<push::PushResult> last_push_;
  tamp::SolveResult last_solve_;
  int solves_ = 0;
  std::optional<tamp::ExecutionResult> execution_;
  std::string outcome_;
  StepStatus StepStage();
  // the time spent working: closed steps' seconds, plus the open step's since it began
  double worked_s_ = 0.0;
  std::optional<std::chrono::steady_clock::time_point> step_started_;
  SolveWatcher watcher_;
  Clock clock_;
};

}  // namespace pushtamp::hybrid
