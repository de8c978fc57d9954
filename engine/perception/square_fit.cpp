#include "engine/perception/square_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/perception/cube_estimator.h"

namespace pushtamp::perception::internal {

void SquareCorners(const Square& s, double h, const cv::Point& offset, cv::Point* out) {
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  const double corner[4][2] = {{h, h}, {-h, h}, {-h, -h}, {h, -h}};
  for (int k = 0; k < 4; ++k) {
    const double x = s.col + c * corner[k][0] - sn * corner[k][1] - offset.x;
    const double y = s.row + sn * corner[k][0] + c * corner[k][1] - offset.y;
    out[k] = cv::Point(static_cast<int>(std::lround(x * (1 << kShift))), static_cast<int>(std::lround(y * (1 << kShift))));
  }
}

double RectYaw(const cv::RotatedRect& r) {
  cv::Point2f p[4];
  r.points(p);
  return FoldQuarterTurn(std::atan2(p[1].y - p[0].y, p[1].x - p[0].x));
}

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

void RefineHidden(HiddenSquareFit& fit, std::vector<Square>* squares, const RefineSteps& steps, int only) {
  double step_px = steps.position_px, step_yaw = steps.yaw_rad;
  for (int level = 0; level < steps.levels; ++level, step_px *= 0.5, step_yaw *= 0.5) {
    for (int pass = 0; pass < steps.passes; ++pass) {
      bool improved = false;
      for (size_t i = 0; i < squares->size(); ++i) {
        if (only >= 0 && static_cast<int>(i) != only) continue;
        Square& s = (*squares)[i];
        for (int param = 0; param < 3; ++param) {
          double* value = param == 0 ? &s.col : param == 1 ? &s.row : &s.yaw;
          const double step = param == 2 ? step_yaw : step_px;
          for (double sign : {1.0, -1.0}) {
            const Square before = s;
            const double old = *value;
            *value = old + sign * step;
            const cv::Rect where = fit.Bounds(before) | fit.Bounds(s);
            const Square after = s;
            s = before;
            const int was = fit.LocalCost(*squares, where);
            s = after;
            if (fit.LocalCost(*squares, where) < was) {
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

std::vector<cv::Point2f> LargestPatch(const std::vector<cv::Point2f>& cells, const cv::Size& size) {
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  for (const cv::Point2f& p : cells) m.at<std::uint8_t>(static_cast<int>(p.y), static_cast<int>(p.x)) = 1;
  cv::morphologyEx(m, m, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
  int best = 0;
  for (int l = 1; l < n; ++l) {
    if (best == 0 || stats.at<int>(l, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = l;
  }
  std::vector<cv::Point2f> out;
  if (best == 0) return out;
  for (int r = 0; r < size.height; ++r) {
    for (int c = 0; c < size.width; ++c) {
      if (labels.at<int>(r, c) == best) out.emplace_back(static_cast<float>(c), static_cast<float>(r));
    }
  }
  return out;
}

void RefineSquares(SquareFit& fit, std::vector<Square>* squares, const RefineSteps& steps) {
  int cost = fit.Cost(*squares);
  double step_px = steps.position_px, step_yaw = steps.yaw_rad;
  for (int level = 0; level < steps.levels; ++level, step_px *= 0.5, step_yaw *= 0.5) {
    for (int pass = 0; pass < steps.passes; ++pass) {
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

}  // namespace pushtamp::perception::internal
