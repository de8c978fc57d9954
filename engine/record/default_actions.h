#pragma once

// the default push executor and observer (assets/config), made on first use with a headless gl
// context of their own that each use makes current: what replay and the cli need for push
// actions and observations
#include <memory>

#include "engine/record/action.h"
#include "engine/record/recorder.h"

namespace pushtamp::perception {
class Observer;
}  // namespace pushtamp::perception
namespace pushtamp::render {
class EglContext;
}  // namespace pushtamp::render

namespace pushtamp::record {

class DefaultActions {
 public:
  explicit DefaultActions(const robot::RobotModel& model);
  ~DefaultActions();
  DefaultActions(const DefaultActions&) = delete;
  DefaultActions& operator=(const DefaultActions&) = delete;

  ActionContext& context() { return context_; }
  // the observer's images of a scene (its context made current)
  ObserveFn observe();
  bool gl_made() const { return gl_ != nullptr; }

 private:
  void Make();

  const robot::RobotModel& model_;
  ActionContext context_;
  std::unique_ptr<render::EglContext> gl_;
  std::unique_ptr<perception::Observer> observer_;
  std::unique_ptr<push::PushExecutor> executor_;
};

}  // namespace pushtamp::record
