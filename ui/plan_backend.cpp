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

const std::string& ExecutedRun::PhaseOf(int frame) const {
  static const std::string none;
  if (frame < 0 || frame >= static_cast<int>(frames.size())) return none;
  const int p = frames[frame].phase;
  return p >= 0 && p < static_cast<int>(phases.size()) ? phases[p] : none;
}

scene::Scene ExecutedRun::SceneAt(const scene::Scene& scene, int frame) const {
  scene::Scene shown = scene;
  if (frame < 0 || frame >= static_cast<int>(frames.size())) return shown;
  const Frame& f = frames[frame];
  // bodies by name: a traced body the scene does not have is left out
  auto place = [&](std::vector<scene::Box>& boxes) {
    for (scene::Box& b : boxes) {
      for (size_t k = 0; k < bodies.size() && k < f.X_WB.size(); ++k) {
        if (bodies[k] == b.name) b.set_X_WB(f.X_WB[k]);
      }
    }
  };
  place(shown.blocks);
  place(shown.walls);
  return shown;
}

#ifndef PUSHTAMP_UI_HAVE_TAMP
std::unique_ptr<PlanBackend> MakePlanBackend(const robot::RobotModel&) {
  return std::make_unique<UnavailablePlanBackend>();
}
#endif

}  // namespace pushtamp::ui
