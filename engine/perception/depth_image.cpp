#include "engine/perception/depth_image.h"

#include <cmath>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/perception/images.h"

namespace pushtamp::perception {

cv::Mat DepthToMetres(const cv::Mat& depth) {
  if (depth.empty()) throw Error("depth image: empty");
  if (depth.channels() != 1) throw Error("depth image: expected one channel (16UC1 mm or 32FC1 m)");
  cv::Mat out(depth.size(), CV_32F);
  if (depth.depth() == CV_16U) {
    depth.convertTo(out, CV_32F, 0.001);
    return out;
  }
  if (depth.depth() != CV_32F) throw Error("depth image: expected 16UC1 (millimetres) or 32FC1 (metres)");
  for (int v = 0; v < depth.rows; ++v) {
    const float* in = depth.ptr<float>(v);
    float* o = out.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) o[u] = std::isfinite(in[u]) && in[u] > 0.0f ? in[u] : 0.0f;
  }
  return out;
}

cv::Mat DepthToMillimetres(const cv::Mat& depth_m) {
  if (depth_m.type() != CV_32F) throw Error("depth image: expected CV_32F metres");
  cv::Mat out(depth_m.size(), CV_16U);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* in = depth_m.ptr<float>(v);
    std::uint16_t* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const double mm = std::round(static_cast<double>(in[u]) * 1000.0);
      o[u] = std::isfinite(mm) && mm > 0.0 && mm <= 65535.0 ? static_cast<std::uint16_t>(mm) : 0;
    }
  }
  return out;
}

DepthNoiseConfig LoadDepthNoiseConfig(const std::filesystem::path& path) {
  const std::string source = path.string();
  const nlohmann::json j = ParseJsonFile(source);
  JsonReader root(j, "", source);
  JsonReader n = root.Object("depth_noise");
  DepthNoiseConfig c;
  c.sigma_m = n.NonNegative("sigma_m");
  c.sigma_per_m2 = n.NonNegative("sigma_per_m2");
  c.hole_probability = n.NonNegative("hole_probability");
  if (c.hole_probability > 1.0) throw FieldError(source, n.Child("hole_probability"), "must lie in [0, 1]");
  const long long blobs = n.Integer("hole_blobs");
  if (blobs < 0 || blobs > 100000) throw FieldError(source, n.Child("hole_blobs"), "expected 0..100000");
  c.hole_blobs = static_cast<int>(blobs);
  c.hole_blob_max_radius_px = n.NonNegative("hole_blob_max_radius_px");
  c.edge_jump_m = n.Positive("edge_jump_m");
  const long long width = n.Integer("edge_width_px");
  if (width < 0 || width > 50) throw FieldError(source, n.Child("edge_width_px"), "expected 0..50");
  c.edge_width_px = static_cast<int>(width);
  c.edge_dropout_probability = n.NonNegative("edge_dropout_probability");
  if (c.edge_dropout_probability > 1.0) throw FieldError(source, n.Child("edge_dropout_probability"), "must lie in [0, 1]");
  c.quantum_m = n.NonNegative("quantum_m");
  return c;
}

DepthNoiseConfig DefaultDepthNoiseConfig() { return LoadDepthNoiseConfig(AssetPath("config/depth_noise.json")); }

cv::Mat SensorDepthMm(const render::Frame& frame, const DepthNoiseConfig* noise, std::uint64_t seed) {
  const cv::Mat clean = DepthImage(frame);
  return DepthToMillimetres(noise ? AddDepthNoise(clean, *noise, seed) : clean);
}

cv::Mat AddDepthNoise(const cv::Mat& depth_m, const DepthNoiseConfig& config, std::uint64_t seed) {
  if (depth_m.type() != CV_32F) throw Error("depth noise: expected CV_32F metres");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // edges of the clean image: the local depth range over a 3 x 3 window exceeds the jump
  cv::Mat edges;
  if (config.edge_width_px > 0 && config.edge_dropout_probability > 0.0) {
    cv::Mat hi, lo;
    cv::dilate(depth_m, hi, cv::Mat());
    cv::erode(depth_m, lo, cv::Mat());
    cv::Mat range = hi - lo;
    edges = range >= config.edge_jump_m;
    if (config.edge_width_px > 1) {
      const int k = 2 * (config.edge_width_px - 1) + 1;
      cv::dilate(edges, edges, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
    }
  }
  cv::Mat out = depth_m.clone();
  for (int v = 0; v < out.rows; ++v) {
    float* d = out.ptr<float>(v);
    const std::uint8_t* e = edges.empty() ? nullptr : edges.ptr<std::uint8_t>(v);
    for (int u = 0; u < out.cols; ++u) {
      // every draw is made for every pixel, so the stream does not depend on the image
      const double noise = gauss(rng);
      const double hole = unit(rng);
      const double edge = unit(rng);
      if (!(d[u] > 0.0f)) continue;
      double z = d[u];
      z += (config.sigma_m + config.sigma_per_m2 * z * z) * noise;
      if (config.quantum_m > 0.0) z = std::round(z / config.quantum_m) * config.quantum_m;
      if (hole < config.hole_probability || (e && e[u] && edge < config.edge_dropout_probability) || !(z > 0.0)) z = 0.0;
      d[u] = static_cast<float>(z);
    }
  }
  // round holes
  for (int i = 0; i < config.hole_blobs; ++i) {
    const int u = static_cast<int>(unit(rng) * out.cols);
    const int v = static_cast<int>(unit(rng) * out.rows);
    const int r = static_cast<int>(std::round(unit(rng) * config.hole_blob_max_radius_px));
    cv::circle(out, cv::Point(u, v), r, cv::Scalar(0.0), cv::FILLED);
  }
  return out;
}

cv::Mat CleanDepth(const cv::Mat& depth_m, int max_radius_px) {
  if (depth_m.type() != CV_32F) throw Error("clean depth: expected CV_32F metres");
  cv::Mat filled = depth_m.clone();
  cv::Mat valid = filled > 0.0f;
  // grow the windows until every hole near valid pixels is filled: with the farthest surface
  // around it, so a hole beside an edge never makes a surface that is not there (a mean would
  // stand a phantom step between a cube's top and the floor)
  for (int r = 1; r <= max_radius_px && static_cast<size_t>(cv::countNonZero(valid)) < valid.total(); ++r) {
    cv::Mat farthest;
    cv::dilate(filled, farthest, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * r + 1, 2 * r + 1)));
    for (int v = 0; v < filled.rows; ++v) {
      float* f = filled.ptr<float>(v);
      std::uint8_t* ok = valid.ptr<std::uint8_t>(v);
      const float* far = farthest.ptr<float>(v);
      for (int u = 0; u < filled.cols; ++u) {
        if (ok[u] || !(far[u] > 0.0f)) continue;
        f[u] = far[u];
        ok[u] = 255;
      }
    }
  }
  cv::Mat out;
  cv::medianBlur(filled, out, 3);
  out.setTo(0.0f, ~valid);
  return out;
}

DepthObservationOptions DepthObservationOptionsOf(const ObservationConfig& config) {
  DepthObservationOptions o;
  o.rows = config.rows;
  o.cols = config.cols;
  o.bin_margin_m = config.bin_margin_m;
  o.top_view = config.top_view;
  return o;
}

DepthObservation ObserveDepth(const cv::Mat& depth_m, const render::Camera& camera, const scene::BinSpec& bin,
                              const DepthObservationOptions& options) {
  if (depth_m.type() != CV_32F) throw Error("observe depth: expected CV_32F metres (see DepthToMetres)");
  if (depth_m.cols != camera.width_px || depth_m.rows != camera.height_px) {
    throw Error("observe depth: the image is " + std::to_string(depth_m.cols) + " x " + std::to_string(depth_m.rows) +
                " but the camera " + std::to_string(camera.width_px) + " x " + std::to_string(camera.height_px));
  }
  if (camera.projection != render::Camera::Projection::kPerspective) throw Error("observe depth: needs a pinhole camera");
  DepthObservation out;
  out.depth_m = CleanDepth(depth_m);
  out.object_grid = BinInteriorGrid(bin, options.rows, options.cols);
  out.bin_grid = BinOuterGrid(bin, options.bin_margin_m, options.rows, options.cols);
  // where each pixel's surface point lies: the bin interior (objects) or a wall footprint
  const Eigen::Matrix3d R = camera.X_WC.linear();
  const Eigen::Vector3d t = camera.X_WC.translation();
  const Eigen::Vector2d in_lo = bin.center_xy_m - 0.5 * bin.inner_size_m;
  const Eigen::Vector2d in_hi = bin.center_xy_m + 0.5 * bin.inner_size_m;
  const Eigen::Vector2d out_lo = in_lo - Eigen::Vector2d::Constant(bin.wall_thickness_m);
  const Eigen::Vector2d out_hi = in_hi + Eigen::Vector2d::Constant(bin.wall_thickness_m);
  const double clear = options.wall_clearance_m;
  cv::Mat objects_mask(depth_m.size(), CV_8U), walls_mask(depth_m.size(), CV_8U);
  // the ray of pixel (u, v) in world axes is R (x_u, y_v, 1): a column term plus a row term
  std::vector<Eigen::Vector2d> column_xy(depth_m.cols);
  for (int u = 0; u < depth_m.cols; ++u) column_xy[u] = R.col(0).head<2>() * ((u - camera.cx) / camera.fx);
  cv::parallel_for_(cv::Range(0, depth_m.rows), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const float* d = out.depth_m.ptr<float>(v);
      std::uint8_t* om = objects_mask.ptr<std::uint8_t>(v);
      std::uint8_t* wm = walls_mask.ptr<std::uint8_t>(v);
      const Eigen::Vector2d row_xy = (R * Eigen::Vector3d(0.0, (v - camera.cy) / camera.fy, 1.0)).head<2>();
      for (int u = 0; u < depth_m.cols; ++u) {
        om[u] = wm[u] = 0;
        if (!(d[u] > 0.0f)) continue;
        const double x = t.x() + d[u] * (row_xy.x() + column_xy[u].x());
        const double y = t.y() + d[u] * (row_xy.y() + column_xy[u].y());
        const bool inside = x > in_lo.x() + clear && x < in_hi.x() - clear && y > in_lo.y() + clear && y < in_hi.y() - clear;
        const bool interior_grown = x > in_lo.x() - clear && x < in_hi.x() + clear && y > in_lo.y() - clear && y < in_hi.y() + clear;
        const bool in_outer = x > out_lo.x() - clear && x < out_hi.x() + clear && y > out_lo.y() - clear && y < out_hi.y() + clear;
        om[u] = inside;
        wm[u] = in_outer && !interior_grown;
      }
    }
  });
  out.objects = BinaryTopView(out.depth_m, camera, out.object_grid, options.top_view, objects_mask);
  out.bin = BinaryTopView(out.depth_m, camera, out.bin_grid, options.top_view, walls_mask);
  return out;
}

}  // namespace pushtamp::perception
