#pragma once

// what the teleop panel's background jobs work on (ui/panels/teleop_panel.cpp): the teleop world,
// its recorder and a headless gl context of the worker's own for the push executor and the
// recorder's observations. while a job is in flight only its worker touches the world; the ui
// thread uses it between jobs and draws from a TeleopView taken then.
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "engine/perception/observer.h"
#include "engine/push/push_executor.h"
#include "engine/record/recorder.h"
#include "engine/record/replay.h"
#include "engine/render/egl_context.h"
#include "engine/teleop/teleop.h"
#include "ui/jobs.h"

namespace pushtamp::ui {

// what the panel shows of the teleop world
struct TeleopView {
  Eigen::VectorXd q_arm;
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // the tool
  double finger_m = 0.0;
  double open_finger_m = 0.0;
  std::optional<std::string> held, between;  // the held cube, the cube between the fingers
  int recorded_steps = 0;
};
TeleopView ViewOf(const teleop::Teleop& teleop, const record::Recorder* recorder);

// a worker's gl: an egl context (current only while a job runs), an observer like the studio's
// and the default push executor over it. made and used on workers, one at a time.
class TeleopWorkerGl {
 public:
  TeleopWorkerGl(const robot::RobotModel& robot, const perception::ObservationConfig& observation,
                 const motion::MotionConfig& motion);
  ~TeleopWorkerGl();
  TeleopWorkerGl(const TeleopWorkerGl&) = delete;
  TeleopWorkerGl& operator=(const TeleopWorkerGl&) = delete;

  void MakeCurrent() { context_->MakeCurrent(); }
  void ReleaseCurrent() { context_->ReleaseCurrent(); }
  push::PushExecutor& executor() { return *executor_; }
  perception::Observation Observe(const scene::Scene& scene) const { return observer_->Observe(scene); }

 private:
  std::unique_ptr<render::EglContext> context_;
  std::unique_ptr<perception::Observer> observer_;
  std::unique_ptr<push::PushExecutor> executor_;
};

struct TeleopWorld {
  TeleopWorld(const robot::RobotModel& robot, const perception::ObservationConfig& observation)
      : robot(robot), observation(observation) {}
  // the worker's gl goes on a thread of its own, so the ui thread's context stays current
  ~TeleopWorld();
  TeleopWorld(const TeleopWorld&) = delete;
  TeleopWorld& operator=(const TeleopWorld&) = delete;

  const robot::RobotModel& robot;
  perception::ObservationConfig observation;
  std::unique_ptr<teleop::Teleop> teleop;
  std::unique_ptr<record::Recorder> recorder;  // when recording
  std::unique_ptr<record::Player> player;      // when playing a recording back (then no teleop)
  std::unique_ptr<TeleopWorkerGl> gl;          // made by the first job
};

// what a job hands back to the ui thread
struct TeleopJobResult {
  teleop::MoveResult move;
  bool cancelled = false;  // the action was undone (see RunTeleopJob)
  std::string error;       // what it threw, if it did
  scene::Scene scene;      // the teleop world's scene afterwards
  Eigen::VectorXd q;
  TeleopView view;
};

// one action on a worker, with the world's gl current: the context's pushes and the recorder's
// observations go through it (CurrentTeleopJobGl). when recording it is recorded exactly as
// Recorder::Apply records it. the push itself cannot stop half-way: a cancel seen once it is
// done puts the world back at the state before it (recorded as a set_state to that state, so a
// replay stays exact).
TeleopJobResult RunTeleopJob(TeleopWorld& world, const nlohmann::json& action, record::ActionContext& context,
                             const CancelFlag& cancel);

// what a playback step hands back to the ui thread
struct PlaybackStepResult {
  StepStatus status = StepStatus::FAILED;
  std::string error;  // what it threw, if it did
  scene::Scene scene;
  Eigen::VectorXd q;
  int next_step = 0;
  record::ReplayReport report;
};

// the player's next recorded action on a worker, with the world's gl current
PlaybackStepResult RunPlaybackStep(TeleopWorld& world, const motion::MotionConfig& motion);

// the gl of the teleop job this thread runs; nullptr on any other thread (the ui's)
TeleopWorkerGl* CurrentTeleopJobGl();

}  // namespace pushtamp::ui
