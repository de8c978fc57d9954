#include "engine/record/default_actions.h"

#include "engine/perception/observer.h"
#include "engine/push/push_executor.h"
#include "engine/render/egl_context.h"

namespace pushtamp::record {

DefaultActions::DefaultActions(const robot::RobotModel& model) : model_(model) {
  context_.motion = motion::DefaultMotionConfig();
  context_.pusher = [this]() -> push::PushExecutor& {
    Make();
    gl_->MakeCurrent();
    return *executor_;
  };
}

DefaultActions::~DefaultActions() {
  // gl objects go while their context is current
  if (gl_) gl_->MakeCurrent();
  executor_.reset();
  observer_.reset();
}

void DefaultActions::Make() {
  if (gl_) return;
  gl_ = render::EglContext::Create();
  observer_ = std::make_unique<perception::Observer>(perception::DefaultObservationConfig());
  executor_ = std::make_unique<push::PushExecutor>(model_, *observer_, push::DefaultPushConfig(), context_.motion);
}

ObserveFn DefaultActions::observe() {
  return [this](const scene::Scene& scene) {
    Make();
    gl_->MakeCurrent();
    return observer_->Observe(scene);
  };
}

}  // namespace pushtamp::record
