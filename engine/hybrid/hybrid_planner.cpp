#include "engine/hybrid/hybrid_planner.h"

#include "engine/common/error.h"

namespace pushtamp::hybrid {

const char* ToString(Stage stage) {
  switch (stage) {
    case Stage::kSolve: return "solve";
    case Stage::kPropose: return "propose";
    case Stage::kPush: return "push";
    case Stage::kExecute: return "execute";
    case Stage::kDone: return "done";
  }
  return "?";
}

HybridPlanner::HybridPlanner(pusher::PushOracle& oracle, pusher::Pusher* pusher, HybridConfig config, uint64_t seed)
    : oracle_(oracle), pusher_(pusher), config_(config), rng_(seed) {
  if (config_.max_pushes < 0) throw Error("hybrid planner: max_pushes must be >= 0");
  if (!(config_.budget_s > 0)) throw Error("hybrid planner: the budget must be > 0 s");
}

double HybridPlanner::elapsed_s() const {
  const double open = step_started_ ? std::chrono::duration<double>(Now() - *step_started_).count() : 0.0;
  return worked_s_ + open;
}

std::chrono::steady_clock::time_point HybridPlanner::Now() const {
  return clock_ ? clock_() : std::chrono::steady_clock::now();
}

namespace {

// counts the time of one initialize() or step() into the planner's worked seconds
class WorkTimer {
 public:
  WorkTimer(std::optional<std::chrono::steady_clock::time_point>* started, double* worked,
            std::function<std::chrono::steady_clock::time_point()> now)
      : started_(started), worked_(worked), now_(std::move(now)) {
    *started_ = now_();
  }
  ~WorkTimer() {
    *worked_ += std::chrono::duration<double>(now_() - **started_).count();
    started_->reset();
  }
  WorkTimer(const WorkTimer&) = delete;
  WorkTimer& operator=(const WorkTimer&) = delete;

 private:
  std::optional<std::chrono::steady_clock::time_point>* started_;
  double* worked_;
  std::function<std::chrono::steady_clock::time_point()> now_;
};

}  // namespace

StepStatus HybridPlanner::initialize(const scene::Scene& scene) {
  worked_s_ = 0.0;
  const WorkTimer timer(&step_started_, &worked_s_, [this] { return Now(); });
  truth_ = scene;
  pushes_.clear();
  tried_.Clear();
  proposals_.clear();
  chosen_.reset();
  last_push_.reset();
  execution_.reset();
  last_solve_ = tamp::SolveResult{};
  solves_ = 0;
  outcome_.clear();
  pose_errors_ = PoseErrors{};
  estimates_ = 0;
  perception_failed_ = false;
  initialized_ = true;
  stage_ = Stage::kSolve;
  status_ = StepStatus::IN_PROGRESS;
  Believe();
  return status_;
}

bool HybridPlanner::Believe() {
  if (!estimator_) {
    scene_ = truth_;
    observation_ = oracle_.Observe(scene_);
    return true;
  }
  // the pusher sees the estimate rendered by the oracle's observer, as on a robot (docs/ros.md), so
  // a push's validity compares renders with renders
  scene_ = estimator_->Estimate(truth_);
  observation_ = oracle_.Observe(scene_);
  ++estimates_;
  const PoseErrors e = ComparePoses(truth_, scene_);
  pose_errors_.Include(e);
  if (e.complete()) return true;
  perception_failed_ = true;
  Finish(StepStatus::FAILED, "perception: estimate " + std::to_string(estimates_) + " missed " + std::to_string(e.missed) +
                                 " of " + std::to_string(e.cubes) + " cube(s) and saw " + std::to_string(e.extra) +
                                 " that are not there: " + DescribeMisses(truth_, scene_));
  return false;
}

StepStatus HybridPlanner::Finish(StepStatus status, std::string why) {
  stage_ = Stage::kDone;
  outcome_ = std::move(why);
  return status_ = status;
}

StepStatus HybridPlanner::step() {
  if (!initialized_) throw Error("hybrid planner: step() before initialize()");
  if (status_ != StepStatus::IN_PROGRESS) return status_;
  const WorkTimer timer(&step_started_, &worked_s_, [this] { return Now(); });
  return StepStage();
}

StepStatus HybridPlanner::StepStage() {
  if (remaining_s() <= 0) return Finish(StepStatus::TIMEOUT, "the budget ran out before the " + std::string(ToString(stage_)));
  switch (stage_) {
    case Stage::kSolve: {
      // as tamp::Solver::solve, with the watcher between the steps
      const auto t0 = std::chrono::steady_clock::now();
      const tamp::Solver& solver = oracle_.solver();
      auto session = solver.start(scene_, remaining_s(), solver.default_algorithm());
      session->initialize();
      while (session->step() == StepStatus::IN_PROGRESS) {
        if (watcher_ && !watcher_(session->solver())) return Finish(StepStatus::FAILED, "cancelled during the solve");
      }
      last_solve_ = session->result();
      last_solve_.stats.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++solves_;
      // the verdict on the scene the last push left
      if (!pushes_.empty() && pushes_.back().solver_called) {
        pushes_.back().solve_status = last_solve_.status;
        pushes_.back().solve_s = last_solve_.stats.total_s;
      }
      if (last_solve_.solved()) {
        stage_ = config_.execute ? Stage::kExecute : Stage::kDone;
        if (!config_.execute) return Finish(StepStatus::SOLVED, "a plan was found (not executed)");
        return status_;
      }
      if (last_solve_.status == StepStatus::TIMEOUT) return Finish(StepStatus::TIMEOUT, "the solver ran out of budget");
      if (!pusher_) return Finish(StepStatus::FAILED, "the solver found no plan and there is no pusher");
      if (static_cast<int>(pushes_.size()) >= config_.max_pushes) {
        return Finish(StepStatus::FAILED, std::to_string(pushes_.size()) + " pushes and still unsolvable");
      }
      stage_ = Stage::kPropose;
      return status_;
    }
    case Stage::kPropose: {
      proposals_ = pusher_->Propose(observation_.objects, config_.proposals);
      chosen_ = pusher_->Choose(observation_.objects, rng_, tried_.avoid());
      stage_ = Stage::kPush;
      return status_;
    }
    case Stage::kPush: {
      // with an estimator the push runs in the true scene (judged by its renders), and the belief
      // is estimated again from a new image of the scene it left, whatever the push did
      const push::PushResult r = estimator_ ? oracle_.Execute(truth_, *chosen_) : oracle_.Execute(scene_, *chosen_, &observation_);
      pushes_.push_back(pusher::RecordPush(r));
      tried_.Record(*chosen_, r.valid());
      last_push_ = r;
      chosen_.reset();
      truth_ = r.scene_after;
      if (estimator_) {
        if (!Believe()) return status_;
      } else {
        scene_ = r.scene_after;
        observation_ = r.observation_after;
      }
      // an invalid push changed nothing the solver has not seen (or the scene was put back)
      if (r.valid()) {
        pushes_.back().solver_called = true;
        stage_ = Stage::kSolve;
      } else if (static_cast<int>(pushes_.size()) >= config_.max_pushes) {
        return Finish(StepStatus::FAILED, std::to_string(pushes_.size()) + " pushes and still unsolvable");
      } else {
        stage_ = Stage::kPropose;
      }
      return status_;
    }
    case Stage::kExecute: {
      execute::ExecuteConfig how = execute::DefaultExecuteConfig();
      if (config_.execution) how.mode = *config_.execution;
      how.trace_rate_hz = config_.trace_rate_hz;
      execution_ = tamp::ExecutePlan(oracle_.model(), truth_, last_solve_, oracle_.motion(), how);
      truth_ = scene_ = execution_->scene_after;
      // the execution is part of the budget: a run that went over it is no success
      if (remaining_s() <= 0) return Finish(StepStatus::TIMEOUT, "the budget ran out during the execution");
      if (execution_->succeeded()) return Finish(StepStatus::SOLVED, "every cube on the plate");
      const std::string first = execution_->problems.empty() ? "no problem named" : execution_->problems.front();
      return Finish(StepStatus::FAILED, "the plan's execution failed: " + first + " (" +
                                            std::to_string(scene_.blocks.size() - execution_->blocks_on_plate) +
                                            " cube(s) off the plate, " + std::to_string(execution_->collisions) +
                                            " colliding sample(s), " + std::to_string(execution_->problems.size()) +
                                            " problem(s))");
    }
    case Stage::kDone: return status_;
  }
  return status_;
}

void HybridPlanner::Reobserve(const scene::Scene& scene) {
  if (!initialized_) throw Error("hybrid planner: Reobserve() before initialize()");
  if (estimator_) throw Error("hybrid planner: Reobserve() with an estimator (the planner estimates the scene itself)");
  truth_ = scene_ = scene;
  observation_ = oracle_.Observe(scene_);
}

StepStatus HybridPlanner::search() {
  while (step() == StepStatus::IN_PROGRESS) {
  }
  return status_;
}

int HybridPlanner::invalid_pushes() const {
  int n = 0;
  for (const pusher::EpisodePush& p : pushes_) n += p.valid ? 0 : 1;
  return n;
}

}  // namespace pushtamp::hybrid
