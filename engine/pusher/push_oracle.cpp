#include "engine/pusher/push_oracle.h"

#include <atomic>
#include <thread>

#include "engine/common/error.h"
#include "engine/perception/images.h"
#include "engine/render/egl_context.h"

namespace pushtamp::pusher {

namespace {

std::atomic<long long> wall_capped_solves{0};
std::atomic<long long> work_capped_solves{0};

// makes the oracle's context current for one call and leaves none current afterwards
class CurrentContext {
 public:
  explicit CurrentContext(render::EglContext& context) : context_(context) { context_.MakeCurrent(); }
  ~CurrentContext() { context_.ReleaseCurrent(); }
  CurrentContext(const CurrentContext&) = delete;
  CurrentContext& operator=(const CurrentContext&) = delete;

 private:
  render::EglContext& context_;
};

}  // namespace

long long WallCappedSolves() { return wall_capped_solves.load(); }
long long WorkCappedSolves() { return work_capped_solves.load(); }

PushOracle::PushOracle(std::shared_ptr<const robot::RobotModel> model, const push::PushConfig& push,
                       const motion::MotionConfig& motion, const perception::ObservationConfig& observation,
                       const tamp::Solver& solver, RewardConfig reward)
    : model_(std::move(model)), context_(render::EglContext::Create()), solver_(solver), motion_(motion), reward_(reward) {
  if (!(reward_.tau_s > 0)) throw Error("push oracle: tau_s must be > 0");
  if (!(reward_.tau_work > 0)) throw Error("push oracle: tau_work must be > 0");
  observer_ = std::make_unique<perception::Observer>(observation);
  executor_ = std::make_unique<push::PushExecutor>(*model_, *observer_, push, motion);
  context_->ReleaseCurrent();
}

PushOracle::~PushOracle() {
  // the observer's gl objects go with the context they were made in, made current on a thread of
  // its own: the destroying thread may have another context current (the caller's egl context,
  // which this would leave released, or a glfw window's glx one, where glvnd refuses to make an
  // egl context current and MakeCurrent would throw out of the destructor)
  std::thread([this] {
    context_->MakeCurrent();
    executor_.reset();
    observer_.reset();
    context_->ReleaseCurrent();
  }).join();
}

Eigen::VectorXd PushOracle::Home(const scene::Scene& scene) const {
  return model_->FullPositions(Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7), scene.robot.finger_m);
}

perception::Observation PushOracle::Observe(const scene::Scene& scene) {
  const CurrentContext current(*context_);
  return observer_->Observe(scene);
}

cv::Mat PushOracle::View(const scene::Scene& scene) {
  const CurrentContext current(*context_);
  return perception::RgbImage(observer_->View(scene));
}

render::Frame PushOracle::CameraFrame(const scene::Scene& scene) {
  const CurrentContext current(*context_);
  return observer_->CameraFrame(scene);
}

tamp::SolveResult PushOracle::Solve(const scene::Scene& scene) const {
  tamp::SolveResult r = solver_.solve(scene, reward_.tau_s, solver_.default_algorithm(), reward_.tau_work);
  if (r.stats.wall_capped) ++wall_capped_solves;
  if (r.stats.work_capped) ++work_capped_solves;
  return r;
}

push::PushResult PushOracle::Execute(const scene::Scene& scene, const push::PushAction& action,
                                     const perception::Observation* before) {
  const CurrentContext current(*context_);
  return executor_->Execute(scene, action, Home(scene), before);
}

PushOutcome PushOracle::Push(const scene::Scene& scene, const push::PushAction& action,
                             const perception::Observation* before) {
  PushOutcome out;
  out.push = Execute(scene, action, before);
  if (!out.push.valid()) {
    out.reward = reward_.invalid_reward;
    return out;
  }
  // a valid push: the solver judges the scene it left (eq. 3)
  out.solve = Solve(out.push.scene_after);
  out.solver_called = true;
  out.solvable = out.solve.solved();
  out.reward = out.solvable ? reward_.solved_reward : 0.0F;
  return out;
}

void ObjectsToFloats(const cv::Mat& objects, float* out) {
  if (objects.type() != CV_8U) throw Error("object image: expected CV_8U");
  for (int r = 0; r < objects.rows; ++r) {
    const uint8_t* row = objects.ptr<uint8_t>(r);
    for (int c = 0; c < objects.cols; ++c) *out++ = row[c] ? 1.0F : 0.0F;
  }
}

}  // namespace pushtamp::pusher
