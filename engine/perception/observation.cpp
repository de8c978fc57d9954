#include "engine/perception/observation.h"

#include <cmath>
#include <limits>
#include <vector>

#include "engine/common/error.h"

namespace pushtamp::perception {

Eigen::Vector2d GridSpec::CellCentre(int row, int col) const {
  return {max_xy_m.x() - (row + 0.5) * cell_dx_m(), max_xy_m.y() - (col + 0.5) * cell_dy_m()};
}

bool GridSpec::CellOf(const Eigen::Vector2d& xy_m, int* row, int* col) const {
  const double r = (max_xy_m.x() - xy_m.x()) / cell_dx_m();
  const double c = (max_xy_m.y() - xy_m.y()) / cell_dy_m();
  if (!(r >= 0.0 && r < rows && c >= 0.0 && c < cols)) return false;
  *row = static_cast<int>(r);
  *col = static_cast<int>(c);
  return true;
}

GridSpec BinInteriorGrid(const scene::BinSpec& bin, int rows, int cols) {
  if (rows <= 0 || cols <= 0) throw Error("observation grid: rows and cols must be positive");
  GridSpec g;
  g.min_xy_m = bin.center_xy_m - 0.5 * bin.inner_size_m;
  g.max_xy_m = bin.center_xy_m + 0.5 * bin.inner_size_m;
  g.rows = rows;
  g.cols = cols;
  return g;
}

GridSpec BinOuterGrid(const scene::BinSpec& bin, double margin_m, int rows, int cols) {
  GridSpec g = BinInteriorGrid(bin, rows, cols);
  const double grow = bin.wall_thickness_m + margin_m;
  g.min_xy_m -= Eigen::Vector2d::Constant(grow);
  g.max_xy_m += Eigen::Vector2d::Constant(grow);
  return g;
}

cv::Mat HeightAboveFloor(const cv::Mat& depth_m, const render::Camera& camera, double floor_z_m) {
  if (depth_m.type() != CV_32F) throw Error("height: depth must be CV_32F metres");
  cv::Mat height(depth_m.size(), CV_32F);
  const Eigen::Matrix3d R = camera.X_WC.linear();
  const Eigen::Vector3d t = camera.X_WC.translation();
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* d = depth_m.ptr<float>(v);
    float* h = height.ptr<float>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      if (!(d[u] > 0.0f)) {
        h[u] = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      const Eigen::Vector3d p_W = R * camera.BackProject(u, v, d[u]) + t;
      h[u] = static_cast<float>(p_W.z() - floor_z_m);
    }
  }
  return height;
}

cv::Mat BinaryTopView(const cv::Mat& depth_m, const render::Camera& camera, const GridSpec& grid,
                      const TopViewOptions& options, const cv::Mat& pixel_mask) {
  if (depth_m.type() != CV_32F) throw Error("top view: depth must be CV_32F metres");
  if (depth_m.cols != camera.width_px || depth_m.rows != camera.height_px) {
    throw Error("top view: depth image size differs from the camera's");
  }
  if (!pixel_mask.empty() && (pixel_mask.size() != depth_m.size() || pixel_mask.type() != CV_8U)) {
    throw Error("top view: pixel mask must be CV_8U of the depth image's size");
  }
  if (!(options.step_m > 0.0) || !(options.tolerance_m > 0.0)) throw Error("top view: step and tolerance must be positive");
  if (grid.rows <= 0 || grid.cols <= 0) throw Error("top view: grid needs rows and cols");

  // the search never goes above the highest surface the camera saw. z_W of a pixel is
  // d * (a_u + b_v + k) + t_z for a perspective camera and a_u + b_v + k d + t_z for an
  // orthographic one, so per-column and per-row terms make this cheap
  double seen_top = -std::numeric_limits<double>::infinity();
  {
    const Eigen::Vector3d r2 = camera.X_WC.linear().row(2).transpose();
    const double tz = camera.X_WC.translation().z() - options.floor_z_m;
    const bool persp = camera.projection == render::Camera::Projection::kPerspective;
    std::vector<double> a(depth_m.cols);
    for (int u = 0; u < depth_m.cols; ++u) a[u] = r2.x() * (u - camera.cx) / camera.fx;
    for (int v = 0; v < depth_m.rows; ++v) {
      const double b = r2.y() * (v - camera.cy) / camera.fy;
      const float* d = depth_m.ptr<float>(v);
      const std::uint8_t* m = pixel_mask.empty() ? nullptr : pixel_mask.ptr<std::uint8_t>(v);
      for (int u = 0; u < depth_m.cols; ++u) {
        if (!(d[u] > 0.0f) || (m && !m[u])) continue;
        const double h = persp ? d[u] * (a[u] + b + r2.z()) + tz : a[u] + b + r2.z() * d[u] + tz;
        seen_top = std::max(seen_top, h);
      }
    }
  }
  cv::Mat out = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);
  const double top = std::min(options.max_height_m, seen_top + options.step_m);
  if (!(top >= options.min_height_m)) return out;
  const int steps = static_cast<int>(std::floor((top - options.min_height_m) / options.step_m)) + 1;

  // world -> camera as a 3x4 for the inner loop
  const Eigen::Isometry3d X_CW = camera.X_WC.inverse();
  const Eigen::Matrix3d R = X_CW.linear();
  const Eigen::Vector3d t = X_CW.translation();
  const bool perspective = camera.projection == render::Camera::Projection::kPerspective;
  // between two samples the expected depth moves by at most one step; allow the tolerance on top
  const double jump_limit = 2.0 * options.step_m + options.tolerance_m;
  // rows are independent: spread them over opencv's worker threads
  cv::parallel_for_(cv::Range(0, grid.rows), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) {
      for (int c = 0; c < grid.cols; ++c) {
        const Eigen::Vector2d xy = grid.CellCentre(r, c);
        const Eigen::Vector3d base_C = R * Eigen::Vector3d(xy.x(), xy.y(), options.floor_z_m) + t;
        const Eigen::Vector3d up_C = R.col(2);
        // f = seen depth - expected depth along the line: positive above a surface (the camera
        // sees past the point), negative inside or behind it. a surface top is where f turns
        // from >= 0 to < 0 smoothly; a jump means an occluding edge, not a surface at this cell.
        bool have_previous = false;
        double previous_f = 0.0;
        for (int k = 0; k < steps; ++k) {
          const double h = top - k * options.step_m;
          const Eigen::Vector3d p_C = base_C + h * up_C;
          have_previous = have_previous && p_C.z() > 0.0;
          if (p_C.z() <= 0.0) continue;
          const double u = perspective ? camera.fx * p_C.x() / p_C.z() + camera.cx : camera.fx * p_C.x() + camera.cx;
          const double v = perspective ? camera.fy * p_C.y() / p_C.z() + camera.cy : camera.fy * p_C.y() + camera.cy;
          const int ui = static_cast<int>(std::lround(u)), vi = static_cast<int>(std::lround(v));
          const bool usable = ui >= 0 && vi >= 0 && ui < depth_m.cols && vi < depth_m.rows &&
                              (pixel_mask.empty() || pixel_mask.at<std::uint8_t>(vi, ui)) &&
                              depth_m.at<float>(vi, ui) > 0.0f;
          if (!usable) {
            have_previous = false;
            continue;
          }
          const double f = depth_m.at<float>(vi, ui) - p_C.z();
          if (have_previous && previous_f >= 0.0 && f < 0.0 && previous_f - f <= jump_limit) {
            out.at<std::uint8_t>(r, c) = 1;
            break;
          }
          have_previous = true;
          previous_f = f;
        }
      }
    }
  });
  return out;
}

}  // namespace pushtamp::perception
