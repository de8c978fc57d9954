#pragma once

// a plan backend that hands every call to another (the engine's): a test overrides the calls it
// watches or holds, and the rest reach the real solver unchanged

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ui/plan_backend.h"

namespace pushtamp::ui::ui_tests {

class ForwardingPlanBackend : public PlanBackend {
 public:
  explicit ForwardingPlanBackend(std::unique_ptr<PlanBackend> inner) : inner_(std::move(inner)) {}
  bool available() const override { return inner_->available(); }
  std::string status() const override { return inner_->status(); }
  double time_limit_s() const override { return inner_->time_limit_s(); }
  void Start(const scene::Scene& scene) override { inner_->Start(scene); }
  bool Step() override { return inner_->Step(); }
  Plan Result() override { return inner_->Result(); }
  std::string Progress() const override { return inner_->Progress(); }
  void Introspect(std::vector<std::string>* optimistic_plan, std::vector<std::string>* stream_plan,
                  std::vector<std::string>* bindings) const override {
    inner_->Introspect(optimistic_plan, stream_plan, bindings);
  }

 private:
  std::unique_ptr<PlanBackend> inner_;
};

}  // namespace pushtamp::ui::ui_tests
