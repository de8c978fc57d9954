#include "ui/panels/teleop_world.h"

#include <thread>

#include "engine/push/push_config.h"
#include "engine/record/action.h"

namespace pushtamp::ui {

namespace {

// set while this thread runs a teleop job
thread_local TeleopWorkerGl* t_job_gl = nullptr;

// the job's gl current on this thread for its lifetime
class JobGlScope {
 public:
  explicit JobGlScope(TeleopWorkerGl& gl) : gl_(gl) {
    gl_.MakeCurrent();
    t_job_gl = &gl_;
  }
  ~JobGlScope() {
    t_job_gl = nullptr;
    gl_.ReleaseCurrent();
  }
  JobGlScope(const JobGlScope&) = delete;
  JobGlScope& operator=(const JobGlScope&) = delete;

 private:
  TeleopWorkerGl& gl_;
};

}  // namespace

TeleopView ViewOf(const teleop::Teleop& teleop, const record::Recorder* recorder) {
  TeleopView v;
  v.q_arm = teleop.q_arm();
  v.X_WT = teleop.ToolPose();
  v.finger_m = teleop.finger_m();
  v.open_finger_m = teleop.options().open_finger_m;
  if (teleop.held()) v.held = teleop.held()->block;
  v.between = teleop.CubeBetweenFingers();
  v.recorded_steps = recorder ? recorder->steps() : 0;
  return v;
}

TeleopWorkerGl::TeleopWorkerGl(const robot::RobotModel& robot, const perception::ObservationConfig& observation,
                               const motion::MotionConfig& motion)
    : context_(render::EglContext::Create()) {
  observer_ = std::make_unique<perception::Observer>(observation);
  executor_ = std::make_unique<push::PushExecutor>(robot, *observer_, push::DefaultPushConfig(), motion);
  context_->ReleaseCurrent();
}

TeleopWorkerGl::~TeleopWorkerGl() {
  // the observer's gl objects go with the context they were made in
  context_->MakeCurrent();
  executor_.reset();
  observer_.reset();
  context_->ReleaseCurrent();
}

TeleopWorld::~TeleopWorld() {
  if (gl) std::thread([this] { gl.reset(); }).join();
}

TeleopWorkerGl* CurrentTeleopJobGl() { return t_job_gl; }

namespace {

TeleopWorkerGl& Gl(TeleopWorld& world, const motion::MotionConfig& motion) {
  if (!world.gl) world.gl = std::make_unique<TeleopWorkerGl>(world.robot, world.observation, motion);
  return *world.gl;
}

}  // namespace

TeleopJobResult RunTeleopJob(TeleopWorld& world, const nlohmann::json& action, record::ActionContext& context,
                             const CancelFlag& cancel) {
  Gl(world, context.motion);
  TeleopJobResult out;
  {
    const JobGlScope scope(*world.gl);
    teleop::Teleop& t = *world.teleop;
    const teleop::Snapshot before = t.State();
    try {
      // as Recorder::Apply: the action, then (unless cancelled) its record
      const std::string source = world.recorder ? world.recorder->source() : "teleop panel";
      out.move = record::Apply(t, action, source, context);
      if (cancel.cancelled()) {
        out.cancelled = true;
        if (world.recorder) {
          world.recorder->RecordOutcome(record::SetStateAction(before), {true, "", 0}, before);
        } else {
          t.Reset(before);
        }
      } else if (world.recorder) {
        world.recorder->RecordApplied(action, out.move);
      }
    } catch (const std::exception& e) {
      out.error = e.what();
    }
  }
  out.scene = world.teleop->Scene();
  out.q = world.teleop->q();
  out.view = ViewOf(*world.teleop, world.recorder.get());
  return out;
}

PlaybackStepResult RunPlaybackStep(TeleopWorld& world, const motion::MotionConfig& motion) {
  record::Player& player = *world.player;
  PlaybackStepResult out;
  {
    const JobGlScope scope(Gl(world, motion));
    try {
      out.status = player.step();
    } catch (const std::exception& e) {
      out.status = StepStatus::FAILED;
      out.error = e.what();
    }
  }
  out.scene = player.teleop().Scene();
  out.q = player.teleop().q();
  out.next_step = player.next_step();
  out.report = player.report();
  return out;
}

}  // namespace pushtamp::ui
