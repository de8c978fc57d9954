// the push panel's backend over engine/push (compiled in when that module is built)
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "engine/common/error.h"
#include "engine/motion/motion_config.h"
#include "engine/push/push_config.h"
#include "engine/push/push_executor.h"
#include "engine/render/egl_context.h"
#include "ui/engine_convert.h"
#include "ui/push_backend.h"

namespace pushtamp::ui {

PushOutcome PushOutcomeFrom(const push::PushResult& r) {
  PushOutcome o;
  o.cells = PushCells{r.action.sx, r.action.sy, r.action.ex, r.action.ey};
  o.valid_i = PushFlag{r.valid_i, r.valid_i ? "a motion plan exists" : r.reason_i};
  char text[200];
  std::snprintf(text, sizeof(text), "objects ||o - o'|| = %.2f %s eps %.2f", r.objects_l2,
                r.objects_l2 > r.epsilon ? ">" : "<=", r.epsilon);
  o.valid_e = PushFlag{r.valid_e, r.valid_e ? std::string(text) : r.reason_e + " (" + text + ")"};
  std::snprintf(text, sizeof(text), "bin ||o - o'|| = %.2f %s eps %.2f", r.bin_l2, r.bin_l2 > r.epsilon ? ">" : "<=",
                r.epsilon);
  o.valid_c = PushFlag{r.valid_c, r.valid_c ? std::string(text) : r.reason_c + " (" + text + ")"};
  o.valid = r.valid();
  o.after = r.scene_after;
  o.objects_before = r.objects_before;
  o.objects_after = r.objects_after;
  o.bin_before = r.bin_before;
  o.bin_after = r.bin_after;
  o.objects_l2 = r.objects_l2;
  o.bin_l2 = r.bin_l2;
  o.p_start_W = r.p_start_W;
  o.p_end_W = r.p_end_W;
  o.trajectory = r.transit;
  for (const auto& q : r.trajectory.q) o.trajectory.push_back(q);
  o.q_after = r.q_after;
  o.scene_reset = r.scene_reset;
  std::snprintf(text, sizeof(text), "plan %.2f s, simulate %.2f s (%.2f s simulated), observe %.2f s", r.plan_s,
                r.simulate_s, r.simulated_s, r.observe_s);
  o.timing = text;
  return o;
}

namespace {

// what a push runs with on a worker thread: a headless gl context of its own (current only
// inside Execute, so successive jobs on different threads may use it, one at a time), an
// observer like the studio's and the push executor over them
class WorkerExecutor {
 public:
  WorkerExecutor(const robot::RobotModel& robot, const perception::ObservationConfig& observation,
                 const push::PushConfig& config)
      : context_(render::EglContext::Create()) {
    observer_ = std::make_unique<perception::Observer>(observation);
    executor_ = std::make_unique<push::PushExecutor>(robot, *observer_, config, motion::DefaultMotionConfig());
    context_->ReleaseCurrent();
  }
  ~WorkerExecutor() {
    // the observer's gl objects go with the context they were made in
    context_->MakeCurrent();
    executor_.reset();
    observer_.reset();
    context_->ReleaseCurrent();
  }
  WorkerExecutor(const WorkerExecutor&) = delete;
  WorkerExecutor& operator=(const WorkerExecutor&) = delete;

  push::PushResult Execute(const scene::Scene& scene, const push::PushAction& action, const Eigen::VectorXd& q) {
    context_->MakeCurrent();
    try {
      push::PushResult r = executor_->Execute(scene, action, q);
      context_->ReleaseCurrent();
      return r;
    } catch (...) {
      context_->ReleaseCurrent();
      throw;
    }
  }

 private:
  std::unique_ptr<render::EglContext> context_;
  std::unique_ptr<perception::Observer> observer_;
  std::unique_ptr<push::PushExecutor> executor_;
};

class EnginePushBackend : public PushBackend {
 public:
  EnginePushBackend(const robot::RobotModel& robot, const perception::Observer& observer)
      : config_(push::DefaultPushConfig()), robot_(robot), observation_(observer.config()) {
    grid_.origin_xy_m = config_.grid.origin_xy_m;
    grid_.cell_m = Eigen::Vector2d(config_.grid.cell_m, config_.grid.cell_m);
    grid_.nx = config_.grid.cells_x;
    grid_.ny = config_.grid.cells_y;
    grid_.push_height_m = config_.push_height_m;
  }
  ~EnginePushBackend() override {
    // its context is made current on the thread that destroys it: a thread of its own, so the
    // ui thread's context stays current
    if (worker_) std::thread([this] { worker_.reset(); }).join();
  }
  EnginePushBackend(const EnginePushBackend&) = delete;
  EnginePushBackend& operator=(const EnginePushBackend&) = delete;

  bool available() const override { return true; }
  std::string status() const override {
    char text[160];
    std::snprintf(text, sizeof(text), "engine/push: %d x %d cells of %.3f m, motion planned, run in bullet",
                  grid_.nx, grid_.ny, grid_.cell_m.x());
    return text;
  }
  PushGrid grid() const override { return grid_; }

  // on the "push.execute" worker, one call at a time; the first makes the worker's context
  PushOutcome Execute(const scene::Scene& scene, const PushCells& cells, const Eigen::VectorXd& q_robot) override {
    const push::PushAction action{cells.sx, cells.sy, cells.ex, cells.ey};
    if (!worker_) worker_ = std::make_unique<WorkerExecutor>(robot_, observation_, config_);
    return PushOutcomeFrom(worker_->Execute(scene, action, q_robot));
  }

 private:
  push::PushConfig config_;
  const robot::RobotModel& robot_;
  perception::ObservationConfig observation_;
  std::unique_ptr<WorkerExecutor> worker_;
  PushGrid grid_;
};

}  // namespace

std::unique_ptr<PushBackend> MakePushBackend(const StudioConfig&, const robot::RobotModel& robot,
                                             perception::Observer& observer) {
  return std::make_unique<EnginePushBackend>(robot, observer);
}

}  // namespace pushtamp::ui
