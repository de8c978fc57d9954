#include "engine/perception/observation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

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

render::Camera TopDownGridCamera(const GridSpec& grid, double eye_z_m, double near_m, double far_m) {
  if (grid.rows <= 0 || grid.cols <= 0) throw Error("grid camera: rows and cols must be positive");
  if (!(grid.cell_dx_m() > 0.0 && grid.cell_dy_m() > 0.0)) throw Error("grid camera: the grid has no area");
  if (!(far_m > near_m)) throw Error("grid camera: need near < far");
  render::Camera c;
  c.projection = render::Camera::Projection::kOrthographic;
  c.width_px = grid.cols;
  c.height_px = grid.rows;
  // image x runs along -y of the world (columns), image y along -x (rows), the view down -z
  c.fx = 1.0 / grid.cell_dy_m();
  c.fy = 1.0 / grid.cell_dx_m();
  c.cx = 0.5 * grid.cols - 0.5;
  c.cy = 0.5 * grid.rows - 0.5;
  c.near_m = near_m;
  c.far_m = far_m;
  c.X_WC = Eigen::Isometry3d::Identity();
  c.X_WC.linear() << 0, -1, 0,  //
      -1, 0, 0,                  //
      0, 0, -1;
  const Eigen::Vector2d centre = 0.5 * (grid.min_xy_m + grid.max_xy_m);
  c.X_WC.translation() = Eigen::Vector3d(centre.x(), centre.y(), eye_z_m);
  return c;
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

  // which pixels a sample may read (the mask's and measured), summed for box queries: a cell whose
  // whole line projects onto pixels none of which is usable reads 0 without walking the line
  // (most cells of the bin image: only the walls' pixels count there)
  cv::Mat usable = depth_m > 0.0f;
  if (!pixel_mask.empty()) usable &= pixel_mask != 0;
  cv::Mat usable_sum;
  cv::integral(usable, usable_sum, CV_32S);
  // the count of usable pixels (nearest-pixel indices) in [u0, u1] x [v0, v1], clipped to the image
  auto usable_in = [&](int u0, int u1, int v0, int v1) {
    u0 = std::max(u0, 0), v0 = std::max(v0, 0);
    u1 = std::min(u1, depth_m.cols - 1), v1 = std::min(v1, depth_m.rows - 1);
    if (u0 > u1 || v0 > v1) return 0;
    return usable_sum.at<int>(v1 + 1, u1 + 1) - usable_sum.at<int>(v0, u1 + 1) - usable_sum.at<int>(v1 + 1, u0) +
           usable_sum.at<int>(v0, u0);
  };
  const float* depth_data = depth_m.ptr<float>(0);
  const std::uint8_t* usable_data = usable.ptr<std::uint8_t>(0);
  const size_t depth_stride = depth_m.step1(), usable_stride = usable.step1();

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
        struct Sample {
          bool in_image = false, usable = false;
          int ui = -1, vi = -1;
          double f = 0.0;
        };
        auto sample = [&](int k) {
          Sample s;
          const double h = top - k * options.step_m;
          const Eigen::Vector3d p_C = base_C + h * up_C;
          if (p_C.z() <= 0.0) return s;
          const double u = perspective ? camera.fx * p_C.x() / p_C.z() + camera.cx : camera.fx * p_C.x() + camera.cx;
          const double v = perspective ? camera.fy * p_C.y() / p_C.z() + camera.cy : camera.fy * p_C.y() + camera.cy;
          // the nearest pixel, inside the image (u + 0.5 > 0, so the cast rounds down)
          if (!(u > -0.5 && v > -0.5 && u + 0.5 < depth_m.cols && v + 0.5 < depth_m.rows)) return s;
          s.in_image = true;
          s.ui = static_cast<int>(u + 0.5);
          s.vi = static_cast<int>(v + 0.5);
          const float d = depth_data[s.vi * depth_stride + s.ui];
          s.usable = usable_data[s.vi * usable_stride + s.ui] != 0;
          s.f = d - p_C.z();
          return s;
        };
        // where the line's two ends project (unclipped): every sample's pixel lies in the box
        // they span, the line being straight in the image while it stays in front of the camera
        // (grown by a pixel for rounding)
        auto end_pixel = [&](int k, double* u, double* v) {
          const Eigen::Vector3d p_C = base_C + (top - k * options.step_m) * up_C;
          if (p_C.z() <= 0.0) return false;
          *u = perspective ? camera.fx * p_C.x() / p_C.z() + camera.cx : camera.fx * p_C.x() + camera.cx;
          *v = perspective ? camera.fy * p_C.y() / p_C.z() + camera.cy : camera.fy * p_C.y() + camera.cy;
          return true;
        };
        double u_top, v_top, u_bottom, v_bottom;
        if (end_pixel(0, &u_top, &v_top) && end_pixel(steps - 1, &u_bottom, &v_bottom) &&
            usable_in(static_cast<int>(std::floor(std::min(u_top, u_bottom) + 0.5)) - 1,
                      static_cast<int>(std::floor(std::max(u_top, u_bottom) + 0.5)) + 1,
                      static_cast<int>(std::floor(std::min(v_top, v_bottom) + 0.5)) - 1,
                      static_cast<int>(std::floor(std::max(v_top, v_bottom) + 0.5)) + 1) == 0) {
          continue;
        }
        // the whole line seen through one pixel (a top-down grid camera, or straight below a
        // pinhole looking down): f falls steadily down the line by less than the jump limit a
        // step, so it meets a surface exactly when the pixel is usable and f turns negative
        // between the line's two ends
        const Sample first = sample(0), last = sample(steps - 1);
        if (up_C.z() < 0.0 && first.in_image && last.in_image && first.ui == last.ui && first.vi == last.vi) {
          out.at<std::uint8_t>(r, c) = first.usable && first.f >= 0.0 && last.f < 0.0;
          continue;
        }
        bool have_previous = false;
        double previous_f = 0.0;
        for (int k = 0; k < steps; ++k) {
          const Sample s = k == 0 ? first : k == steps - 1 ? last : sample(k);
          if (!s.usable) {
            have_previous = false;
            continue;
          }
          if (have_previous && previous_f >= 0.0 && s.f < 0.0 && previous_f - s.f <= jump_limit) {
            out.at<std::uint8_t>(r, c) = 1;
            break;
          }
          have_previous = true;
          previous_f = s.f;
        }
      }
    }
  });
  return out;
}

}  // namespace pushtamp::perception
