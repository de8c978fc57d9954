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
  void Start(const scene::Scene&) override { throw Error(status()); }
  bool Step() override { return true; }
  Plan Result() override { return Plan{{}, status()}; }
  std::string Progress() const override { return ""; }
  double time_limit_s() const override { return 0.0; }
};

}  // namespace

#ifndef PUSHTAMP_UI_HAVE_TAMP
std::unique_ptr<PlanBackend> MakePlanBackend(const robot::RobotModel&) {
  return std::make_unique<UnavailablePlanBackend>();
}
#endif

}  // namespace pushtamp::ui
