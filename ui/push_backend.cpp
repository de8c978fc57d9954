#include "ui/push_backend.h"

#include <cmath>

#include "engine/common/error.h"

namespace pushtamp::ui {

Eigen::Vector2d PushGrid::CellCentre(int ix, int iy) const {
  return origin_xy_m + Eigen::Vector2d(ix * cell_m.x(), iy * cell_m.y());
}
Eigen::Vector2d PushGrid::CellMin(int ix, int iy) const { return CellCentre(ix, iy) - 0.5 * cell_m; }
Eigen::Vector2d PushGrid::CellMax(int ix, int iy) const { return CellCentre(ix, iy) + 0.5 * cell_m; }

bool PushGrid::CellOf(const Eigen::Vector2d& xy_m, int* ix, int* iy) const {
  const Eigen::Vector2d f = (xy_m - origin_xy_m).cwiseQuotient(cell_m) + Eigen::Vector2d(0.5, 0.5);
  const int i = static_cast<int>(std::floor(f.x()));
  const int j = static_cast<int>(std::floor(f.y()));
  if (!Contains(i, j)) return false;
  *ix = i;
  *iy = j;
  return true;
}

namespace {

class UnavailablePushBackend : public PushBackend {
 public:
  UnavailablePushBackend(const StudioConfig& config, std::string why) : why_(std::move(why)) {
    grid_.origin_xy_m = config.grid_fallback.origin_xy_m;
    grid_.cell_m = config.grid_fallback.cell_m;
    grid_.nx = config.grid_fallback.nx;
    grid_.ny = config.grid_fallback.ny;
    grid_.push_height_m = config.grid_fallback.push_height_m;
  }
  bool available() const override { return false; }
  std::string status() const override { return "push execution not available: " + why_; }
  PushGrid grid() const override { return grid_; }
  PushOutcome Execute(const scene::Scene&, const PushCells&, const Eigen::VectorXd&) override {
    throw Error("push execution not available: " + why_);
  }

 private:
  std::string why_;
  PushGrid grid_;
};

}  // namespace

std::unique_ptr<PushBackend> MakeUnavailablePushBackend(const StudioConfig& config, const std::string& why) {
  return std::make_unique<UnavailablePushBackend>(config, why);
}

#ifndef PUSHTAMP_UI_HAVE_PUSH
std::unique_ptr<PushBackend> MakePushBackend(const StudioConfig& config, const robot::RobotModel&,
                                             perception::Observer&) {
  return MakeUnavailablePushBackend(config, "engine/push is not built into this studio");
}
#endif

}  // namespace pushtamp::ui
