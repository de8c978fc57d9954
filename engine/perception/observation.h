#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/render/camera.h"
#include "engine/scene/scene.h"

namespace pushtamp::perception {

// a top-down grid of cells over a world rectangle, laid out as the default bin camera sees
// it: row 0 at the far edge (largest x), column 0 at the left (largest y).
//   cell (r, c) spans x in [x_max - (r+1) dx, x_max - r dx], y in [y_max - (c+1) dy, y_max - c dy]
struct GridSpec {
  Eigen::Vector2d min_xy_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d max_xy_m = Eigen::Vector2d::Zero();
  int rows = 100, cols = 100;

  double cell_dx_m() const { return (max_xy_m.x() - min_xy_m.x()) / rows; }
  double cell_dy_m() const { return (max_xy_m.y() - min_xy_m.y()) / cols; }
  double cell_area_m2() const { return cell_dx_m() * cell_dy_m(); }
  Eigen::Vector2d CellCentre(int row, int col) const;
  // false if (x, y) lies outside the grid
  bool CellOf(const Eigen::Vector2d& xy_m, int* row, int* col) const;
};

// the bin's inner floor rectangle
GridSpec BinInteriorGrid(const scene::BinSpec& bin, int rows, int cols);
// the bin's outer rectangle (walls included) grown by margin_m on every side
GridSpec BinOuterGrid(const scene::BinSpec& bin, double margin_m, int rows, int cols);

// a top-down orthographic camera over a grid, one pixel per cell: pixel (u, v) = (c, r) has its
// centre straight above cell (r, c)'s centre, with the grid's layout (row 0 at x_max, column 0
// at y_max; cells need not be square). the eye is at height eye_z_m over the grid's centre.
render::Camera TopDownGridCamera(const GridSpec& grid, double eye_z_m, double near_m, double far_m);

// height of each pixel's surface point above the floor plane z = floor_z_m (CV_32F metres;
// NaN where the depth is 0 = nothing seen)
cv::Mat HeightAboveFloor(const cv::Mat& depth_m, const render::Camera& camera, double floor_z_m);

struct TopViewOptions {
  double floor_z_m = 0.0;
  double min_height_m = 0.01;   // a cell is 1 where a surface at least this high stands over it
  double max_height_m = 0.30;   // search no higher
  double step_m = 0.002;        // the vertical search step
  double tolerance_m = 0.0015;  // depth noise allowed where the search crosses a surface
};

// a binary top view (CV_8U 0 / 1, grid.rows x grid.cols) from a depth image: cell (r, c) is 1
// when the camera sees a surface point on the vertical line over the cell's centre, between
// min_height_m and max_height_m above the floor. each cell's line is searched from the top down:
// the point at each height is projected into the image and its depth compared with the depth
// seen there; where the seen depth goes from behind the point to in front of it without a jump
// (at most 2 steps + tolerance), the line meets a surface.
// so the image samples footprints at cell centres (not the perspective silhouette: side faces
// and parallax add nothing), and occluded cells read 0.
// pixel_mask (CV_8U, the depth image's size, non-zero = use) limits which pixels count; an
// empty mask uses every pixel.
cv::Mat BinaryTopView(const cv::Mat& depth_m, const render::Camera& camera, const GridSpec& grid,
                      const TopViewOptions& options = {}, const cv::Mat& pixel_mask = cv::Mat());

}  // namespace pushtamp::perception
