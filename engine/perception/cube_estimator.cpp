#include "engine/perception/cube_estimator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "engine/common/assets.h"
#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/perception/square_fit.h"
#include "engine/scene/scene_generators.h"

namespace pushtamp::perception {

namespace {

using internal::CellsRect;
using internal::HiddenSquareFit;
using internal::kShift;
using internal::LargestPatch;
using internal::RectYaw;
using internal::RefineHidden;
using internal::RefineSquares;
using internal::RefineSteps;
using internal::SplitBlob;
using internal::Square;
using internal::SquareCorners;
using internal::SquareFit;

constexpr double kQuarter = M_PI / 2.0;

// the top grid: cell (col, row) has its centre at lo + ((col, row) + 0.5) * res
struct TopGrid {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  double res = 0.001;
  int cols = 0, rows = 0;
  Eigen::Vector2d World(double col, double row) const { return lo + res * Eigen::Vector2d(col + 0.5, row + 0.5); }
  Eigen::Vector2d Cell(const Eigen::Vector2d& xy) const { return (xy - lo) / res - Eigen::Vector2d::Constant(0.5); }
};

// the footprints of cubes on the whole top grid (1 inside)
cv::Mat Footprints(const std::vector<CubePose>& cubes, const TopGrid& grid, double edge_px) {
  cv::Mat m = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);
  cv::Point corners[4];
  for (const CubePose& p : cubes) {
    const Eigen::Vector2d cell = grid.Cell(p.p_WB_xy_m);
    SquareCorners(Square{cell.x(), cell.y(), p.yaw_rad}, 0.5 * edge_px, cv::Point(0, 0), corners);
    cv::fillConvexPoly(m, corners, 4, cv::Scalar(1), cv::LINE_8, kShift);
  }
  return m;
}

// the cells of a level whose ray at the level's top height sees a surface at that height (seen),
// and those whose ray sees something higher first (above): the seen depth against the expected one,
// within the tolerance along the ray
void LevelMasks(const cv::Mat& depth_m, const render::Camera& camera, const TopGrid& grid, double top_z,
                double tolerance_m, cv::Mat* seen, cv::Mat* above) {
  *seen = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);
  *above = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);
  const Eigen::Isometry3d X_CW = camera.X_WC.inverse();
  const Eigen::Matrix3d R = X_CW.linear();
  const Eigen::Vector3d t = X_CW.translation();
  const Eigen::Vector3d up_W_in_C = R.col(2);
  cv::parallel_for_(cv::Range(0, grid.rows), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) {
      std::uint8_t* m = seen->ptr<std::uint8_t>(r);
      std::uint8_t* a = above->ptr<std::uint8_t>(r);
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
        m[c] = std::abs(dz) <= tolerance_m;
        a[c] = dz > tolerance_m;
      }
    }
  });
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
  // optional: files from before the lift rule keep loading
  if (e.Has("lift_press_clearance_m")) c.lift_press_clearance_m = e.NonNegative("lift_press_clearance_m");
  // the stacked-cube fields, with their defaults for a file from before them
  if (e.Has("max_levels")) {
    const long long max_levels = e.Integer("max_levels");
    if (max_levels < 1 || max_levels > 8) throw FieldError(source, e.Child("max_levels"), "expected 1..8");
    c.max_levels = static_cast<int>(max_levels);
  }
  if (e.Has("occlusion_margin_m")) c.occlusion_margin_m = e.NonNegative("occlusion_margin_m");
  if (e.Has("min_visible_fraction")) c.min_visible_fraction = e.Positive("min_visible_fraction");
  return c;
}

CubeEstimatorConfig DefaultCubeEstimatorConfig() {
  return LoadCubeEstimatorConfig(AssetPath("config/depth_noise.json"), scene::DefaultGeneratorConfig().block_edge_m);
}

namespace {

// one blob seen whole (no higher cube hides any of it): its area in faces gives the cube count,
// touching cubes are split by k-means and the squares fitted to the blob, as with one level
void FitSeenBlob(const cv::Mat& labels, int label, const cv::Rect& bounds, int area, const TopGrid& grid, int level,
                 const CubeEstimatorConfig& config, CubeEstimate* out) {
  const double edge_px = config.edge_m / grid.res;
  const double face_px = edge_px * edge_px;
  if (area < config.min_area_fraction * face_px) return;
  const int n = std::max(1, static_cast<int>(std::lround(area / face_px)));
  const int pad = static_cast<int>(std::ceil(0.3 * edge_px)) + 2;
  const cv::Rect box(bounds.x - pad, bounds.y - pad, bounds.width + 2 * pad, bounds.height + 2 * pad);
  cv::Mat blob = cv::Mat::zeros(box.size(), CV_8U);
  std::vector<cv::Point2f> cells;
  cells.reserve(area);
  for (int r = std::max(0, box.y); r < std::min(grid.rows, box.y + box.height); ++r) {
    const int* lab = labels.ptr<int>(r);
    for (int c = std::max(0, box.x); c < std::min(grid.cols, box.x + box.width); ++c) {
      if (lab[c] != label) continue;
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
  if (n > 1) {
    RefineSquares(fit, &squares, RefineSteps{config.refine_levels, 3, config.refine_position_px, config.refine_yaw_rad});
  }
  for (const Square& s : squares) {
    CubePose p;
    p.p_WB_xy_m = grid.World(s.col, s.row);
    p.yaw_rad = FoldQuarterTurn(s.yaw);
    p.level = level;
    p.blob = out->blobs;
    p.blob_cubes = n;
    p.coverage = fit.Coverage(s);
    out->cubes.push_back(p);
  }
  ++out->blobs;
}

// one blob of seen and hidden cells: the hidden part may hold cubes or not, so the count is not
// the area's. the seen area's cubes first, then squares added one at a time where seen cells are
// left unexplained, each kept only if it explains min_visible_fraction of a face more, all refitted
// with wider first steps (a cube mostly hidden has to slide under its neighbour)
void FitHiddenBlob(const cv::Mat& labels, int label, const cv::Rect& bounds, const cv::Mat& seen, const TopGrid& grid,
                   int level, const std::vector<CubePose>& higher, const CubeEstimatorConfig& config, CubeEstimate* out) {
  const double edge_px = config.edge_m / grid.res;
  const double face_px = edge_px * edge_px;
  const int pad = static_cast<int>(std::ceil(edge_px)) + 2;
  const cv::Rect box(bounds.x - pad, bounds.y - pad, bounds.width + 2 * pad, bounds.height + 2 * pad);
  cv::Mat blob = cv::Mat::zeros(box.size(), CV_8U);
  int seen_cells = 0, all_cells = 0;
  for (int r = std::max(0, box.y); r < std::min(grid.rows, box.y + box.height); ++r) {
    const int* lab = labels.ptr<int>(r);
    const std::uint8_t* sn = seen.ptr<std::uint8_t>(r);
    for (int c = std::max(0, box.x); c < std::min(grid.cols, box.x + box.width); ++c) {
      if (lab[c] != label) continue;
      blob.at<std::uint8_t>(r - box.y, c - box.x) = sn[c] ? 1 : 2;
      seen_cells += sn[c] ? 1 : 0;
      ++all_cells;
    }
  }
  HiddenSquareFit fit(blob, cv::Point(0, 0), 0.5 * edge_px);
  // the higher cubes whose centres lie over this blob, in roi cells
  std::vector<Square> above;
  for (const CubePose& up : higher) {
    const Eigen::Vector2d cell = grid.Cell(up.p_WB_xy_m) - Eigen::Vector2d(box.x, box.y);
    const int c = static_cast<int>(std::lround(cell.x())), r = static_cast<int>(std::lround(cell.y()));
    if (c >= 0 && r >= 0 && c < blob.cols && r < blob.rows && blob.at<std::uint8_t>(r, c) != 0) above.push_back(Square{cell.x(), cell.y(), up.yaw_rad});
  }
  const RefineSteps wide{config.refine_levels + 3, 6, 8.0 * config.refine_position_px, 2.0 * config.refine_yaw_rad};
  const RefineSteps narrow{config.refine_levels, 3, config.refine_position_px, config.refine_yaw_rad};
  const int max_cubes = std::max(1, static_cast<int>(std::ceil(all_cells / face_px)));
  const double gain_px = config.min_visible_fraction * face_px;
  // first the cubes the seen cells' area holds, split as in a blob seen whole
  std::vector<Square> squares;
  const std::vector<cv::Point2f> seen_roi = fit.Uncovered({});
  const int n_seen = std::min(max_cubes, static_cast<int>(std::lround(seen_cells / face_px)));
  if (n_seen >= 1) {
    for (const auto& group : n_seen == 1 ? std::vector<std::vector<cv::Point2f>>{seen_roi} : SplitBlob(seen_roi, n_seen)) {
      if (group.size() < 3) continue;
      const cv::RotatedRect rect = CellsRect(group);
      squares.push_back(Square{rect.center.x, rect.center.y, RectYaw(rect)});
    }
    RefineHidden(fit, &squares, wide);
  }
  int cost = fit.Cost(squares);
  // then one more where the largest patch of seen cells is left unexplained, kept if it explains
  // enough more; its yaw tried from four starts (a corner seen alone has a poor rectangle)
  while (static_cast<int>(squares.size()) < max_cubes) {
    const std::vector<cv::Point2f> left = LargestPatch(fit.Uncovered(squares), blob.size());
    if (left.size() < gain_px || left.size() < 3) break;
    // starts: on the patch, and under each higher cube over this blob (a cube seen only by the
    // corners that stick out from under the one on it has its centre near that one's)
    const cv::RotatedRect rect = CellsRect(left);
    std::vector<Square> starts{Square{rect.center.x, rect.center.y, RectYaw(rect)}};
    for (const Square& up : above) starts.push_back(up);
    std::vector<Square> best;
    int best_cost = cost;
    for (const Square& start : starts) {
      for (int turn = 0; turn < 4; ++turn) {
        std::vector<Square> more = squares;
        more.push_back(Square{start.col, start.row, start.yaw + turn * M_PI / 8.0});
        RefineHidden(fit, &more, wide, static_cast<int>(more.size()) - 1);
        const int c = fit.Cost(more);
        if (c < best_cost) best_cost = c, best = std::move(more);
      }
    }
    if (best.empty() || cost - best_cost < gain_px) break;
    // the others settle around the new one
    RefineHidden(fit, &best, narrow);
    squares = std::move(best);
    cost = fit.Cost(squares);
  }
  // each square's yaw tried from three more starts (a cube seen by a corner only fits well turned
  // by any amount near its true yaw's rival minimum)
  for (size_t i = 0; i < squares.size(); ++i) {
    for (int turn = 1; turn < 4; ++turn) {
      std::vector<Square> turned = squares;
      turned[i].yaw += turn * M_PI / 8.0;
      RefineHidden(fit, &turned, wide, static_cast<int>(i));
      const int c = fit.Cost(turned);
      if (c < cost) squares = std::move(turned), cost = c;
    }
  }
  RefineHidden(fit, &squares, narrow);
  cost = fit.Cost(squares);
  // a square that explains too little (its cells explained by the others once they moved) goes
  for (size_t i = squares.size(); i-- > 0;) {
    std::vector<Square> fewer = squares;
    fewer.erase(fewer.begin() + static_cast<std::ptrdiff_t>(i));
    const int c = fit.Cost(fewer);
    if (c - cost < gain_px) squares = std::move(fewer), cost = c;
  }
  if (squares.empty()) return;
  for (const Square& s : squares) {
    CubePose p;
    p.p_WB_xy_m = grid.World(s.col + box.x, s.row + box.y);
    p.yaw_rad = FoldQuarterTurn(s.yaw);
    p.level = level;
    p.blob = out->blobs;
    p.blob_cubes = static_cast<int>(squares.size());
    p.coverage = fit.Coverage(s);
    out->cubes.push_back(p);
  }
  ++out->blobs;
}

}  // namespace

Eigen::Vector3d CubeCentre(const CubePose& cube, const CubeEstimatorConfig& config) {
  return Eigen::Vector3d(cube.p_WB_xy_m.x(), cube.p_WB_xy_m.y(), config.floor_z_m + (cube.level - 0.5) * config.edge_m);
}

CubeEstimate EstimateCubes(const cv::Mat& depth_m, const render::Camera& camera, const scene::BinSpec& bin,
                           const CubeEstimatorConfig& config) {
  if (depth_m.type() != CV_32F) throw Error("estimate cubes: expected CV_32F metres");
  if (depth_m.cols != camera.width_px || depth_m.rows != camera.height_px) throw Error("estimate cubes: image and camera sizes differ");
  if (camera.projection != render::Camera::Projection::kPerspective) throw Error("estimate cubes: needs a pinhole camera");
  if (config.max_levels < 1) throw Error("estimate cubes: max_levels must be at least 1");
  TopGrid grid;
  grid.res = config.resolution_m;
  grid.lo = bin.center_xy_m - 0.5 * bin.inner_size_m;
  grid.cols = static_cast<int>(std::ceil(bin.inner_size_m.x() / grid.res));
  grid.rows = static_cast<int>(std::ceil(bin.inner_size_m.y() / grid.res));
  const double edge_px = config.edge_m / grid.res;
  const double face_px = edge_px * edge_px;
  CubeEstimate out;
  out.top_mask = cv::Mat::zeros(grid.rows, grid.cols, CV_8U);
  out.level_masks.resize(static_cast<size_t>(config.max_levels));
  out.hidden_masks.resize(static_cast<size_t>(config.max_levels));
  const int margin_px = static_cast<int>(std::lround(config.occlusion_margin_m / grid.res));
  // from the highest level down: what the cubes found so far hide is possibly cube below them
  for (int level = config.max_levels; level >= 1; --level) {
    cv::Mat& seen = out.level_masks[static_cast<size_t>(level - 1)];
    cv::Mat above;
    LevelMasks(depth_m, camera, grid, config.floor_z_m + level * config.edge_m, config.top_tolerance_m, &seen, &above);
    if (config.open_px > 1) {
      cv::morphologyEx(seen, seen, cv::MORPH_OPEN,
                       cv::getStructuringElement(cv::MORPH_RECT, cv::Size(config.open_px, config.open_px)));
    }
    cv::morphologyEx(seen, seen, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
    out.top_mask |= seen;
    const std::vector<CubePose> higher = out.cubes;
    cv::Mat hidden;
    if (!higher.empty()) {
      cv::Mat shadow = Footprints(higher, grid, edge_px);
      if (margin_px > 0) {
        cv::dilate(shadow, shadow, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * margin_px + 1, 2 * margin_px + 1)));
      }
      hidden = above & shadow & ~seen;
      out.hidden_masks[static_cast<size_t>(level - 1)] = hidden;
    }
    // blobs of one or more cubes, seen whole or partly hidden
    const cv::Mat mask = hidden.empty() ? seen : (seen | hidden);
    cv::Mat labels, stats, centroids;
    const int n_labels = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    std::vector<int> hidden_in(static_cast<size_t>(n_labels), 0);
    if (!hidden.empty()) {
      for (int r = 0; r < grid.rows; ++r) {
        const int* lab = labels.ptr<int>(r);
        const std::uint8_t* h = hidden.ptr<std::uint8_t>(r);
        for (int c = 0; c < grid.cols; ++c) hidden_in[static_cast<size_t>(lab[c])] += h[c] ? 1 : 0;
      }
    }
    const size_t first_here = out.cubes.size();
    for (int l = 1; l < n_labels; ++l) {
      const cv::Rect bounds(stats.at<int>(l, cv::CC_STAT_LEFT), stats.at<int>(l, cv::CC_STAT_TOP),
                            stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
      if (hidden_in[static_cast<size_t>(l)] == 0) {
        FitSeenBlob(labels, l, bounds, stats.at<int>(l, cv::CC_STAT_AREA), grid, level, config, &out);
      } else {
        FitHiddenBlob(labels, l, bounds, seen, grid, level, higher, config, &out);
      }
    }
    // a cube one level up stands on something: where nothing fitted here is under it, a cube
    // hidden right under it (seen from above, the two are one square)
    if (level < config.max_levels && !higher.empty()) {
      const std::vector<CubePose> here(out.cubes.begin() + static_cast<std::ptrdiff_t>(first_here), out.cubes.end());
      const cv::Mat under = Footprints(here, grid, edge_px);
      for (const CubePose& up : higher) {
        if (up.level != level + 1) continue;
        const cv::Mat own = Footprints({up}, grid, edge_px);
        if (cv::countNonZero(own & under) >= 0.05 * face_px) continue;
        CubePose p = up;
        p.level = level;
        p.hidden = true;
        p.coverage = 0.0;
        p.blob = out.blobs++;
        p.blob_cubes = 1;
        out.cubes.push_back(p);
      }
    }
  }
  // the floor's cubes first, as with one level
  std::stable_sort(out.cubes.begin(), out.cubes.end(), [](const CubePose& a, const CubePose& b) { return a.level < b.level; });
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
    b.p_WB = CubeCentre(cubes[i], config);
    b.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(cubes[i].yaw_rad, Eigen::Vector3d::UnitZ()));
    s.blocks.push_back(b);
  }
  return s;
}

SceneEstimate EstimateScene(const cv::Mat& depth, const render::Camera& camera, const scene::Scene& like_scene,
                            const scene::Box& block, const DepthObservationOptions& observation,
                            const CubeEstimatorConfig& config) {
  // it fits squares of one cube's edge: a scene of other shapes would come out as cubes
  if (!block.is_box()) throw Error("cube estimator: the block it fits is a " + std::string(scene::ShapeKindName(block.shape.kind)) + ", it fits cubes only");
  for (const scene::Box& b : like_scene.blocks) {
    if (!b.is_box()) {
      throw Error("cube estimator: block '" + b.name + "' is a " + scene::ShapeKindName(b.shape.kind) +
                  "; it estimates scenes of cubes only");
    }
  }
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

CubeMatching MatchCubes(const std::vector<scene::Box>& truth, const std::vector<CubePose>& estimate, double max_distance_m,
                        const CubeEstimatorConfig* heights) {
  struct Pair {
    double d;
    int t, e;
  };
  std::vector<Pair> pairs;
  for (size_t t = 0; t < truth.size(); ++t) {
    for (size_t e = 0; e < estimate.size(); ++e) {
      const double d = (truth[t].p_WB.head<2>() - estimate[e].p_WB_xy_m).norm();
      if (heights && std::abs(truth[t].p_WB.z() - CubeCentre(estimate[e], *heights).z()) > max_distance_m) continue;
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
