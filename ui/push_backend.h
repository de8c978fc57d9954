#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/perception/observer.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene.h"
#include "ui/studio_config.h"

namespace pushtamp::ui {

// the push grid as the studio draws it (engine/push's layout): nx x ny cells; cell (ix, iy) has
// its centre at origin + (ix, iy) * cell and spans half a cell either side of it
struct PushGrid {
  Eigen::Vector2d origin_xy_m{0.40, -0.15};
  Eigen::Vector2d cell_m{0.01, 0.01};
  int nx = 21, ny = 31;
  double push_height_m = 0.025;

  Eigen::Vector2d CellCentre(int ix, int iy) const;
  Eigen::Vector2d CellMin(int ix, int iy) const;
  Eigen::Vector2d CellMax(int ix, int iy) const;
  Eigen::Vector2d MinCorner() const { return CellMin(0, 0); }
  Eigen::Vector2d MaxCorner() const { return CellMax(nx - 1, ny - 1); }
  bool Contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx && iy < ny; }
  // false outside the grid
  bool CellOf(const Eigen::Vector2d& xy_m, int* ix, int* iy) const;
};

// a push from the centre of cell (sx, sy) to the centre of cell (ex, ey) (paper, sec. iii-a)
struct PushCells {
  int sx = 0, sy = 0, ex = 0, ey = 0;
};

// one validity criterion (paper eqs. 4-6) and why it holds or not
struct PushFlag {
  bool ok = false;
  std::string reason;
};

// what executing a push did; images are CV_8U 0 / 1
struct PushOutcome {
  PushCells cells;
  PushFlag valid_i, valid_e, valid_c;  // motion plan exists; objects changed; bin unchanged
  bool valid = false;                  // all three
  scene::Scene after;                  // the scene once things settled
  cv::Mat objects_before, objects_after, bin_before, bin_after;
  double objects_l2 = 0.0, bin_l2 = 0.0;
  Eigen::Vector3d p_start_W = Eigen::Vector3d::Zero(), p_end_W = Eigen::Vector3d::Zero();
  std::vector<Eigen::VectorXd> trajectory;  // robot positions as executed, in order (may be empty)
  Eigen::VectorXd q_after;                  // the robot after the push (empty: unchanged)
  bool scene_reset = false;                 // the engine put the scene back (a wall was hit)
  std::string timing;                       // one line on where the time went
};

// the studio's view of engine/push. the adapter over engine/push is compiled in when that
// module exists; otherwise the studio holds the unavailable backend and says so in the panel.
class PushBackend {
 public:
  virtual ~PushBackend() = default;
  virtual bool available() const = 0;
  // one line for the panel: what executes pushes, or why nothing can
  virtual std::string status() const = 0;
  virtual PushGrid grid() const = 0;
  // throws pushtamp::Error when unavailable or for a cell outside the grid
  // q_robot: the robot's full positions before the push. called on a worker thread (the studio's
  // "push.execute" job, one call at a time), never in the ui's gl context: a backend that renders
  // makes a context of its own
  virtual PushOutcome Execute(const scene::Scene& scene, const PushCells& cells, const Eigen::VectorXd& q_robot) = 0;
};

// engine/push when built in (PUSHTAMP_UI_HAVE_PUSH), else a backend that executes nothing and
// draws the fallback grid from the studio config. the observer renders the before/after images
// and lives as long as the backend (the Studio owns both).
std::unique_ptr<PushBackend> MakePushBackend(const StudioConfig& config, const robot::RobotModel& robot,
                                             perception::Observer& observer);
using PushBackendFactory = std::function<std::unique_ptr<PushBackend>(
    const StudioConfig& config, const robot::RobotModel& robot, perception::Observer& observer)>;
std::unique_ptr<PushBackend> MakeUnavailablePushBackend(const StudioConfig& config, const std::string& why);

}  // namespace pushtamp::ui
