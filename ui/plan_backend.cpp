#include "ui/plan_backend.h"

#include "engine/common/error.h"

namespace pushtamp::ui {

namespace {

class UnavailablePlanBackend : public PlanBackend {
 public:
  bool available() const override { return false; }
  std::string status() const override {
    return "tamp solver not available: engine/tamp is not built into this studio";
  }
  Plan Solve(const scene::Scene&) override { throw Error(status()); }
};

}  // namespace

#ifndef PUSHTAMP_UI_HAVE_TAMP
std::unique_ptr<PlanBackend> MakePlanBackend() { return std::make_unique<UnavailablePlanBackend>(); }
#endif

}  // namespace pushtamp::ui
