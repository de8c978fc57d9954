// the plan panel's backend over engine/tamp (compiled in when that module is built)
#include <algorithm>
#include <cstdio>
#include <memory>

#include "engine/common/error.h"
#include "engine/motion/motion_config.h"
#include "engine/tamp/solver.h"
#include "ui/plan_backend.h"
#include "ui/engine_convert.h"

namespace pushtamp::ui {

// the solver's plan as the plan panel lists and plays it
Plan PlanFromSolveResult(const tamp::SolveResult& r, const robot::RobotModel& robot) {
  Plan plan;
  plan.summary = std::string(tamp::ToString(r.status)) + " after " + std::to_string(r.stats.iterations) +
                 " iterations, " + std::to_string(r.stats.searches) + " searches";
  if (!r.solved()) return plan;
  for (const tamp::PlanStep& s : r.steps) {
    PlanAction a;
    a.name = s.action;
    a.object = s.block;
    a.arguments = {s.block};
    a.X_TB = s.X_TB;
    a.has_grasp = true;
    a.X_WG = s.X_WB * s.X_TB.inverse();  // the tool when it holds the block at X_WB
    a.has_pose = true;
    a.X_WO = s.X_WB;
    // to, approach, (attach or detach), the lift (or the approach reversed), back reversed
    auto add = [&](const std::vector<Eigen::VectorXd>& path, bool reversed) {
      for (size_t k = 0; k < path.size(); ++k) {
        const Eigen::VectorXd& q = reversed ? path[path.size() - 1 - k] : path[k];
        a.trajectory.push_back(q.size() == static_cast<int>(robot.arm.size()) ? robot.FullPositions(q, s.finger_m)
                                                                               : q);
      }
    };
    add(s.to, false);
    add(s.approach, false);
    const int at_grasp = static_cast<int>(a.trajectory.size());
    if (s.action == "pick") a.attach_index = at_grasp;
    if (s.action == "place") a.detach_index = at_grasp;
    add(tamp::LiftPath(s), false);
    add(s.back, true);
    plan.actions.push_back(a);
  }
  return plan;
}

ExecutedRun ExecutedRunFrom(const tamp::ExecutionResult& r) {
  ExecutedRun run;
  run.status = r.status();
  run.scene_after = r.scene_after;
  if (r.trace) {
    const execute::ExecutionTrace& t = *r.trace;
    run.rate_hz = t.rate_hz;
    run.bodies = t.bodies;
    run.phases = t.phases;
    run.frames.reserve(t.frames.size());
    for (const execute::TraceFrame& f : t.frames) run.frames.push_back({f.t_s, f.q, f.X_WB, f.phase, f.action});
    run.failure_frame = t.failure_frame;
  }
  if (!r.failures.empty()) {
    const execute::FailureEvent& f = r.failures.front();
    run.failure_what = f.what;
    // the phase is what the engine names first ("place block_3 lower: ..."); the trace has it too
    std::string phase = run.PhaseOf(run.failure_frame);
    if (phase.empty()) phase = f.what.substr(0, f.what.find(':'));
    char at[48];
    std::snprintf(at, sizeof at, " at %.1f s", f.t_s);
    run.failure = std::string(execute::ToString(f.kind)) + " in " + phase + at;
  }
  return run;
}

namespace {

class EnginePlanBackend : public PlanBackend {
 public:
  explicit EnginePlanBackend(const robot::RobotModel& robot)
      : robot_(robot),
        config_(tamp::DefaultTampConfig()),
        solver_(robot, tamp::BinPickingFiles::LoadDefault(), config_, motion::DefaultMotionConfig()) {}

  bool available() const override { return true; }
  std::string status() const override {
    char text[160];
    std::snprintf(text, sizeof(text), "engine/tamp: %s, %.0f s limit", config_.algorithm.c_str(),
                  config_.time_limit_s);
    return text;
  }

  double time_limit_s() const override { return config_.time_limit_s; }

  void Start(const scene::Scene& scene) override {
    session_ = solver_.start(scene, config_.time_limit_s, solver_.default_algorithm());
    state_ = session_->initialize();
  }

  bool Step() override {
    if (!session_) return true;
    if (state_ == tamp::Status::IN_PROGRESS) state_ = session_->step();
    return state_ != tamp::Status::IN_PROGRESS;
  }

  std::string Progress() const override {
    if (!session_) return "";
    const tamp::Statistics& st = session_->solver().statistics();
    char text[160];
    std::snprintf(text, sizeof(text), "%s: %d iterations, %d searches, %d stream calls",
                  tamp::ToString(state_), st.iterations, st.searches, st.stream_calls);
    return text;
  }

  void Introspect(std::vector<std::string>* optimistic_plan, std::vector<std::string>* stream_plan,
                  std::vector<std::string>* bindings) const override {
    if (!session_) return PlanBackend::Introspect(optimistic_plan, stream_plan, bindings);
    *optimistic_plan = session_->solver().optimistic_plan();
    *stream_plan = session_->solver().stream_plan();
    *bindings = session_->solver().bindings();
  }

  Plan Result() override {
    if (!session_) return Plan{{}, "no solve was started"};
    const tamp::SolveResult r = session_->result();
    session_.reset();
    return PlanFromSolveResult(r, robot_);
  }

 private:
  const robot::RobotModel& robot_;
  tamp::TampConfig config_;
  tamp::Solver solver_;
  std::unique_ptr<tamp::SolveSession> session_;
  tamp::Status state_ = tamp::Status::FAILED;
};

}  // namespace

std::unique_ptr<PlanBackend> MakePlanBackend(const robot::RobotModel& robot) {
  return std::make_unique<EnginePlanBackend>(robot);
}

}  // namespace pushtamp::ui
