#include "engine/perception/cube_estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/scene/scene_generators.h"

namespace pushtamp::perception {

namespace {

constexpr double kQuarter = M_PI / 2.0;

// the top grid: cell (col, row) has its centre at lo + ((col, row) + 0.5) * res
struct TopGrid {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  double res = 0.001;
  int cols = 0, rows = 0;
  Eigen::Vector2d World(double col, double row) const { return lo + res * Eigen::Vector2d(col + 0.5, row + 0.5); }
  Eigen::Vector2d Cell(const Eigen::Vector2d& xy) const { return (xy - lo) / res - Eigen::Vector2d::Constant(0.5); }
};

// a square in cell coordinates
struct Square {
  double col = 0, row = 0, yaw = 0;
};

// the four corners of a square of half edge h, as fixed point for fillConvexPoly (shift 4)
constexpr int kShift = 4;
void SquareCorners(const Square& s, double h, const cv::Point& offset, cv::Point* out) {
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  const double corner[4][2] = {{h, h}, {-h, h}, {-h, -h}, {h, -h}};
  for (int k = 0; k < 4; ++k) {
    const double x = s.col + c * corner[k][0] - sn * corner[k][1] - offset.x;
    const double y = s.row + sn * corner[k][0] + c * corner[k][1] - offset.y;
    out[k] = cv::Point(static_cast<int>(std::lround(x * (1 << kShift))), static_cast<int>(std::lround(y * (1 << kShift))));
  }
}

// how many cells of the union of the squares differ from the blob (both inside roi)
class SquareFit {
 public:
  SquareFit(const cv::Mat& blob_roi, const cv::Point& offset, double half_edge_px)
      : blob_(blob_roi), offset_(offset), h_(half_edge_px), canvas_(blob_roi.size(), CV_8U), diff_(blob_roi.size(), CV_8U) {}
  int Cost(const std::vector<Square>& squares) {
    canvas_.setTo(0);
    cv::Point corners[4];
    for (const Square& s : squares) {
      SquareCorners(s, h_, offset_, corners);
      cv::fillConvexPoly(canvas_, corners, 4, cv::Scalar(1), cv::LINE_8, kShift);
    }
    cv::bitwise_xor(canvas_, blob_, diff_);
    return cv::countNonZero(diff_);
  }
  double Coverage(const Square& s) {
    canvas_.setTo(0);
    cv::Point corners[4];
    SquareCorners(s, h_, offset_, corners);
    cv::fillConvexPoly(canvas_, corners, 4, cv::Scalar(1), cv::LINE_8, kShift);
    const int area = cv::countNonZero(canvas_);
    cv::bitwise_and(canvas_, blob_, diff_);
    return area > 0 ? static_cast<double>(cv::countNonZero(diff_)) / area : 0.0;
  }

 private:
  cv::Mat blob_;
  cv::Point offset_;
  double h_;
  cv::Mat canvas_, diff_;
};

// the yaw of a square from the rectangle around its points, folded
double RectYaw(const cv::RotatedRect& r) {
  cv::Point2f p[4];
  r.points(p);
  return FoldQuarterTurn(std::atan2(p[1].y - p[0].y, p[1].x - p[0].x));
}

// the convex hull of cells on the grid: it is the hull of each row's first and last cell, so
// the hull is taken of those (two a row instead of ~2500 a cube: minAreaRect's own hull of every
// cell was half the estimate's time). the rectangle around it is the rectangle around the cells.
cv::RotatedRect CellsRect(const std::vector<cv::Point2f>& cells) {
  float lo_row = cells.front().y, hi_row = lo_row;
  for (const cv::Point2f& p : cells) lo_row = std::min(lo_row, p.y), hi_row = std::max(hi_row, p.y);
  const int n_rows = static_cast<int>(hi_row - lo_row) + 1;
  std::vector<float> first(n_rows, std::numeric_limits<float>::max()), last(n_rows, std::numeric_limits<float>::lowest());
  for (const cv::Point2f& p : cells) {
    const int i = static_cast<int>(p.y - lo_row);
    first[i] = std::min(first[i], p.x);
    last[i] = std::max(last[i], p.x);
  }
  std::vector<cv::Point2f> ends;
  ends.reserve(2 * n_rows);
  for (int i = 0; i < n_rows; ++i) {
    if (first[i] > last[i]) continue;
    ends.emplace_back(first[i], lo_row + static_cast<float>(i));
    if (last[i] != first[i]) ends.emplace_back(last[i], lo_row + static_cast<float>(i));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(ends, hull);
  return cv::minAreaRect(hull);
}

// k-means of the blob's cells into n groups, deterministic: the first centre is the cell
// farthest from the centroid, each next the cell farthest from the centres so far
std::vector<std::vector<cv::Point2f>> SplitBlob(const std::vector<cv::Point2f>& cells, int n) {
  cv::Point2f mean(0, 0);
  for (const auto& c : cells) mean += c;
  mean *= 1.0f / static_cast<float>(cells.size());
  auto farthest = [&](const std::vector<float>& d2) {
    return static_cast<size_t>(std::max_element(d2.begin(), d2.end()) - d2.begin());
  };
  auto dist2 = [](const cv::Point2f& a, const cv::Point2f& b) { return (a - b).dot(a - b); };
  std::vector<float> nearest(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) nearest[i] = dist2(cells[i], mean);
  std::vector<cv::Point2f> centres{cells[farthest(nearest)]};
  for (size_t i = 0; i < cells.size(); ++i) nearest[i] = dist2(cells[i], centres[0]);
  while (static_cast<int>(centres.size()) < n) {
    centres.push_back(cells[farthest(nearest)]);
    for (size_t i = 0; i < cells.size(); ++i) nearest[i] = std::min(nearest[i], dist2(cells[i], centres.back()));
  }
  std::vector<int> label(cells.size(), 0);
  for (int iteration = 0; iteration < 20; ++iteration) {
    bool changed = false;
    for (size_t i = 0; i < cells.size(); ++i) {
      int best = 0;
      float best_d = std::numeric_limits<float>::max();
      for (int k = 0; k < n; ++k) {
        const cv::Point2f d = cells[i] - centres[k];
        if (d.dot(d) < best_d) best_d = d.dot(d), best = k;
      }
      changed |= label[i] != best;
      label[i] = best;
    }
    std::vector<cv::Point2f> sum(n, cv::Point2f(0, 0));
    std::vector<int> count(n, 0);
    for (size_t i = 0; i < cells.size(); ++i) sum[label[i]] += cells[i], ++count[label[i]];
    for (int k = 0; k < n; ++k) {
      if (count[k] > 0) centres[k] = sum[k] * (1.0f / static_cast<float>(count[k]));
    }
    if (!changed && iteration > 0) break;
  }
  std::vector<std::vector<cv::Point2f>> groups(n);
  for (size_t i = 0; i < cells.size(); ++i) groups[label[i]].push_back(cells[i]);
  return groups;
}

// coordinate descent on every square's (col, row, yaw) against the blob, steps halving
void RefineSquares(SquareFit& fit, std::vector<Square>* squares, const CubeEstimatorConfig& config) {
  int cost = fit.Cost(*squares);
  double step_px = config.refine_position_px, step_yaw = config.refine_yaw_rad;
  for (int level = 0; level < config.refine_levels; ++level, step_px *= 0.5, step_yaw *= 0.5) {
    for (int pass = 0; pass < 3; ++pass) {
      bool improved = false;
      for (Square& s : *squares) {
        for (int param = 0; param < 3; ++param) {
          double* value = param == 0 ? &s.col : param == 1 ? &s.row : &s.yaw;
          const double step = param == 2 ? step_yaw : step_px;
          for (double sign : {1.0, -1.0}) {
            const double old = *value;
            *value = old + sign * step;
            const int c = fit.Cost(*squares);
            if (c < cost) {
              cost = c;
              improved = true;
              break;
            }
            *value = old;
          }
        }
      }
      if (!improved) break;
    }
  }
}

}  // namespace

double FoldQuarterTurn(double yaw_rad) {
  double y = std::fmod(yaw_rad + M_PI / 4.0, kQuarter);
  if (y < 0) y += kQuarter;
  return y - M_PI / 4.0;
}

double CubeYawRad(const scene::Box& box) {
  const Eigen::Vector3d x_axis = box.q_WB.toRotationMatrix().col(0);
  return FoldQuarterTurn(std::atan2(x_axis.y(), x_axis.x()));
}

CubeEstimatorConfig LoadCubeEstimatorConfig(const std::filesystem::path& path, double default_edge_m) {
  const std::string source = path.string();
  const nlohmann::json j = ParseJsonFile(source);
  JsonReader root(j, "", source);
  JsonReader e = root.Object("cube_estimator");
  CubeEstimatorConfig c;
  c.edge_m = e.Has("edge_m") ? e.Positive("edge_m") : default_edge_m;
  c.floor_z_m = e.Number("floor_z_m");
  c.resolution_m = e.Positive("resolution_m");
  if (c.resolution_m > c.edge_m / 4.0) throw FieldError(source, e.Child("resolution_m"), "must be at most a quarter of the cube edge");
  c.top_tolerance_m = e.Positive("top_tolerance_m");
  const long long open = e.Integer("open_px");
  if (open < 0 || open > 31) throw FieldError(source, e.Child("open_px"), "expected 0..31");
  c.open_px = static_cast<int>(open);
  c.min_area_fraction = e.Positive("min_area_fraction");
  const long long levels = e.Integer("refine_levels");
  if (levels < 0 || levels > 20) throw FieldError(source, e.Child("refine_levels"), "expected 0..20");
  c.refine_levels = static_cast<int>(levels);
  c.refine_position_px = e.Positive("refine_position_px");
  c.refine_yaw_rad = e.Positive("refine_yaw_rad");
  c.planning_clearance_m = e.NonNegative("planning_clearance_m");
  return c;
}

CubeEstimatorConfig DefaultCubeEstimatorConfig() {
  return LoadCubeEstimatorConfig(AssetPath("config/depth_noise.json"), scene::DefaultGeneratorConfig().block_edge_m);
}

CubeEstimate EstimateCubes(const cv::Mat& depth_m, const render::Camera& camera, const scene::BinSpec& bin,
                           const CubeEstimatorConfig& config) {
  if (depth_m.type() != CV_32F) throw Error("estimate cubes: expected CV_32F metres");
  if (depth_m.cols != camera.width_px || depth_m.rows != camera.height_px) throw Error("estimate cubes: image and camera sizes differ");
  if (camera.projection != render::Camera::Projection::kPerspective) throw Error("estimate cubes: needs a pinhole camera");
  TopGrid grid;
  grid.res = config.resolution_m;
  grid.lo = bin.center_xy_m - 0.5 * bin.inner_size_m;
  grid.cols = static_cast<int>(std::ceil(bin.inner_size_m.x() / grid.res));
  grid.rows = static_cast<int>(std::ceil(bin.inner_size_m.y() / grid.res));
  CubeEstimate out;
  out.top_mask = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);
  // a cell is a cube top where the ray through its centre at the top height sees a surface at
  // that height: the seen depth matches the expected one, within the tolerance along the ray
  const Eigen::Isometry3d X_CW = camera.X_WC.inverse();
  const Eigen::Matrix3d R = X_CW.linear();
  const Eigen::Vector3d t = X_CW.translation();
  const double top_z = config.floor_z_m + config.edge_m;
  const Eigen::Vector3d up_W_in_C = R.col(2);
  cv::parallel_for_(cv::Range(0, grid.rows), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) {
      std::uint8_t* m = out.top_mask.ptr<std::uint8_t>(r);
      for (int c = 0; c < grid.cols; ++c) {
        const Eigen::Vector2d xy = grid.World(c, r);
        const Eigen::Vector3d p_C = R * Eigen::Vector3d(xy.x(), xy.y(), top_z) + t;
        if (p_C.z() <= 0.0) continue;
        const double u = camera.fx * p_C.x() / p_C.z() + camera.cx;
        const double v = camera.fy * p_C.y() / p_C.z() + camera.cy;
        if (!(u > -0.5 && v > -0.5 && u + 0.5 < depth_m.cols && v + 0.5 < depth_m.rows)) continue;
        const float d = depth_m.at<float>(static_cast<int>(v + 0.5), static_cast<int>(u + 0.5));
        if (!(d > 0.0f)) continue;
        // the seen point on the same ray is p_C * d / z: it lies (d / z - 1) p_C further, and
        // the world z of p_C's direction is up_W_in_C . p_C
        const double scale = d / p_C.z() - 1.0;
        const double dz = scale * p_C.dot(up_W_in_C);
        m[c] = std::abs(dz) <= config.top_tolerance_m;
      }
    }
  });
  if (config.open_px > 1) {
    cv::morphologyEx(out.top_mask, out.top_mask, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_RECT, cv::Size(config.open_px, config.open_px)));
  }
  cv::morphologyEx(out.top_mask, out.top_mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));

  // blobs of one or more cubes
  cv::Mat labels, stats, centroids;
  const int n_labels = cv::connectedComponentsWithStats(out.top_mask, labels, stats, centroids, 8, CV_32S);
  const double edge_px = config.edge_m / grid.res;
  const double face_px = edge_px * edge_px;
  for (int l = 1; l < n_labels; ++l) {
    const int area = stats.at<int>(l, cv::CC_STAT_AREA);
    if (area < config.min_area_fraction * face_px) continue;
    const int n = std::max(1, static_cast<int>(std::lround(area / face_px)));
    const int pad = static_cast<int>(std::ceil(0.3 * edge_px)) + 2;
    cv::Rect box(stats.at<int>(l, cv::CC_STAT_LEFT) - pad, stats.at<int>(l, cv::CC_STAT_TOP) - pad,
                 stats.at<int>(l, cv::CC_STAT_WIDTH) + 2 * pad, stats.at<int>(l, cv::CC_STAT_HEIGHT) + 2 * pad);
    cv::Mat blob = cv::Mat::zeros(box.size(), CV_8U);
    std::vector<cv::Point2f> cells;
    cells.reserve(area);
    for (int r = std::max(0, box.y); r < std::min(grid.rows, box.y + box.height); ++r) {
      const int* lab = labels.ptr<int>(r);
      for (int c = std::max(0, box.x); c < std::min(grid.cols, box.x + box.width); ++c) {
        if (lab[c] != l) continue;
        blob.at<std::uint8_t>(r - box.y, c - box.x) = 1;
        cells.emplace_back(static_cast<float>(c), static_cast<float>(r));
      }
    }
    // a first guess per cube from its group of cells, then the squares fitted to the blob
    std::vector<Square> squares;
    for (const auto& group : n == 1 ? std::vector<std::vector<cv::Point2f>>{cells} : SplitBlob(cells, n)) {
      if (group.size() < 3) continue;
      const cv::RotatedRect rect = CellsRect(group);
      Square s;
      s.col = rect.center.x;
      s.row = rect.center.y;
      s.yaw = RectYaw(rect);
      squares.push_back(s);
    }
    SquareFit fit(blob, box.tl(), 0.5 * edge_px);
    if (n > 1) RefineSquares(fit, &squares, config);
    for (const Square& s : squares) {
      CubePose p;
      p.p_WB_xy_m = grid.World(s.col, s.row);
      p.yaw_rad = FoldQuarterTurn(s.yaw);
      p.blob = out.blobs;
      p.blob_cubes = n;
      p.coverage = fit.Coverage(s);
      out.cubes.push_back(p);
    }
    ++out.blobs;
  }
  return out;
}

scene::Scene SceneFromCubes(const scene::Scene& like_scene, const std::vector<CubePose>& cubes, const scene::Box& block,
                            const CubeEstimatorConfig& config) {
  scene::Scene s = like_scene;
  s.blocks.clear();
  s.provenance = scene::Provenance{"depth", 0, std::nullopt};
  for (size_t i = 0; i < cubes.size(); ++i) {
    scene::Box b = block;
    b.name = "block_" + std::to_string(i);
    b.size_m = Eigen::Vector3d::Constant(config.edge_m);
    b.p_WB = Eigen::Vector3d(cubes[i].p_WB_xy_m.x(), cubes[i].p_WB_xy_m.y(), config.floor_z_m + 0.5 * config.edge_m);
    b.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(cubes[i].yaw_rad, Eigen::Vector3d::UnitZ()));
    s.blocks.push_back(b);
  }
  return s;
}

SceneEstimate EstimateScene(const cv::Mat& depth, const render::Camera& camera, const scene::Scene& like_scene,
                            const scene::Box& block, const DepthObservationOptions& observation,
                            const CubeEstimatorConfig& config) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  SceneEstimate out;
  out.observation = ObserveDepth(DepthToMetres(depth), camera, like_scene.bin, observation);
  const auto t1 = Clock::now();
  out.cubes = EstimateCubes(out.observation.depth_m, camera, like_scene.bin, config);
  out.scene = SceneFromCubes(like_scene, out.cubes.cubes, block, config);
  const auto t2 = Clock::now();
  out.observe_s = std::chrono::duration<double>(t1 - t0).count();
  out.estimate_s = std::chrono::duration<double>(t2 - t1).count();
  return out;
}

CubeMatching MatchCubes(const std::vector<scene::Box>& truth, const std::vector<CubePose>& estimate, double max_distance_m) {
  struct Pair {
    double d;
    int t, e;
  };
  std::vector<Pair> pairs;
  for (size_t t = 0; t < truth.size(); ++t) {
    for (size_t e = 0; e < estimate.size(); ++e) {
      const double d = (truth[t].p_WB.head<2>() - estimate[e].p_WB_xy_m).norm();
      if (d <= max_distance_m) pairs.push_back({d, static_cast<int>(t), static_cast<int>(e)});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d || (a.d == b.d && a.t < b.t); });
  std::vector<bool> t_used(truth.size(), false), e_used(estimate.size(), false);
  CubeMatching m;
  for (const Pair& p : pairs) {
    if (t_used[p.t] || e_used[p.e]) continue;
    t_used[p.t] = e_used[p.e] = true;
    CubeMatch cm;
    cm.truth = p.t;
    cm.estimate = p.e;
    cm.position_error_m = p.d;
    cm.yaw_error_rad = std::abs(FoldQuarterTurn(estimate[p.e].yaw_rad - CubeYawRad(truth[p.t])));
    m.matches.push_back(cm);
  }
  for (size_t t = 0; t < truth.size(); ++t) {
    if (!t_used[t]) m.missed.push_back(static_cast<int>(t));
  }
  for (size_t e = 0; e < estimate.size(); ++e) {
    if (!e_used[e]) m.extra.push_back(static_cast<int>(e));
  }
  std::sort(m.matches.begin(), m.matches.end(), [](const CubeMatch& a, const CubeMatch& b) { return a.truth < b.truth; });
  return m;
}

}  // namespace pushtamp::perception
