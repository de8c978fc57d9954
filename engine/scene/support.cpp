// a block's support: the polygon where it touches the floor and the blocks under it, and whether
// its centre lies above it (support.h)
#include "engine/scene/support.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pushtamp::scene {

namespace {

using Polygon = std::vector<Eigen::Vector2d>;

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// counter-clockwise convex hull (monotone chain); collinear points dropped
Polygon SupportHull(Polygon points) {
  std::sort(points.begin(), points.end(),
            [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (points.size() < 3) return points;
  Polygon hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

// the part of a convex polygon (or segment, or point) inside a convex counter-clockwise one
Polygon ClipToConvex(Polygon subject, const Polygon& clip) {
  for (size_t e = 0; e < clip.size() && !subject.empty(); ++e) {
    const Eigen::Vector2d& a = clip[e];
    const Eigen::Vector2d& b = clip[(e + 1) % clip.size()];
    Polygon kept;
    for (size_t i = 0; i < subject.size(); ++i) {
      const Eigen::Vector2d& p = subject[i];
      const Eigen::Vector2d& q = subject[(i + 1) % subject.size()];
      const double dp = Cross(a, b, p), dq = Cross(a, b, q);
      if (dp >= 0.0) kept.push_back(p);
      if (subject.size() > 1 && ((dp >= 0.0) != (dq >= 0.0))) kept.push_back(p + (q - p) * (dp / (dp - dq)));
    }
    subject = std::move(kept);
  }
  return subject;
}

// how far a point lies inside a convex counter-clockwise polygon (negative outside; -inf for
// fewer than three vertices: a segment or a point holds nothing up)
double DepthInside(const Eigen::Vector2d& p, const Polygon& polygon) {
  if (polygon.size() < 3) return -std::numeric_limits<double>::infinity();
  double depth = std::numeric_limits<double>::infinity();
  for (size_t e = 0; e < polygon.size(); ++e) {
    const Eigen::Vector2d& a = polygon[e];
    const Eigen::Vector2d& b = polygon[(e + 1) % polygon.size()];
    depth = std::min(depth, Cross(a, b, p) / (b - a).norm());
  }
  return depth;
}

std::array<Eigen::Vector3d, 8> Corners(const Box& box) {
  std::array<Eigen::Vector3d, 8> out;
  const Eigen::Vector3d h = box.size_m / 2.0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    out[i] = box.p_WB + box.q_WB * s.cwiseProduct(h);
  }
  return out;
}

// a block's top face seen from above: the hull of its four highest corners, and their height
std::pair<Polygon, double> TopFace(const Box& box) {
  std::array<Eigen::Vector3d, 8> c = Corners(box);
  std::sort(c.begin(), c.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.z() > b.z(); });
  Polygon top;
  for (int i = 0; i < 4; ++i) top.push_back(c[i].head<2>());
  return {SupportHull(top), c[0].z()};
}

// the support polygon of blocks[index]: where its corners touch the floor, and where the ones
// touching a block's top lie over that top
Polygon SupportPolygon(const std::vector<Box>& blocks, int index, const SupportSettings& s) {
  const std::array<Eigen::Vector3d, 8> corners = Corners(blocks[index]);
  Polygon points;
  for (const Eigen::Vector3d& c : corners) {
    if (c.z() < s.floor_z_m + s.contact_tolerance_m) points.push_back(c.head<2>());
  }
  for (size_t j = 0; j < blocks.size(); ++j) {
    if (static_cast<int>(j) == index) continue;
    const auto [top, top_z] = TopFace(blocks[j]);
    Polygon touching;
    for (const Eigen::Vector3d& c : corners) {
      if (std::abs(c.z() - top_z) < s.contact_tolerance_m) touching.push_back(c.head<2>());
    }
    if (touching.empty()) continue;
    for (const Eigen::Vector2d& p : ClipToConvex(SupportHull(touching), top)) points.push_back(p);
  }
  return SupportHull(points);
}

// the outline a block casts on the floor: the hull of its eight corners seen from above (a
// tilted block's footprint is wider than its face)
Polygon Silhouette(const Box& box) {
  Polygon points;
  for (const Eigen::Vector3d& c : Corners(box)) points.push_back(c.head<2>());
  return SupportHull(points);
}

double PointToSegment_m(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// the distance between two convex outlines (0 where they overlap)
double SilhouetteGap_m(const Polygon& a, const Polygon& b) {
  for (const Eigen::Vector2d& p : a) {
    if (DepthInside(p, b) >= 0.0) return 0.0;
  }
  for (const Eigen::Vector2d& p : b) {
    if (DepthInside(p, a) >= 0.0) return 0.0;
  }
  double gap = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const Polygon& from = pass == 0 ? a : b;
    const Polygon& to = pass == 0 ? b : a;
    for (const Eigen::Vector2d& p : from) {
      for (size_t e = 0; e < to.size(); ++e) gap = std::min(gap, PointToSegment_m(p, to[e], to[(e + 1) % to.size()]));
    }
  }
  // edges that cross without a vertex inside the other (two rectangles in a cross) overlap
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) {
      const Eigen::Vector2d &p = a[i], &q = a[(i + 1) % a.size()], &r = b[j], &t = b[(j + 1) % b.size()];
      if ((Cross(p, q, r) > 0.0) != (Cross(p, q, t) > 0.0) && (Cross(r, t, p) > 0.0) != (Cross(r, t, q) > 0.0)) return 0.0;
    }
  }
  return gap;
}

}  // namespace

bool StandsOnWhatIsUnderIt(const std::vector<Box>& blocks, int index, const SupportSettings& settings) {
  return DepthInside(blocks[index].p_WB.head<2>(), SupportPolygon(blocks, index, settings)) >= settings.margin_m;
}

std::vector<int> HeldUpBy(const std::vector<Box>& blocks, int index, const SupportSettings& settings) {
  std::vector<int> out;
  if (StandsOnWhatIsUnderIt(blocks, index, settings)) return out;
  const Box& block = blocks[index];
  double bottom_z = std::numeric_limits<double>::infinity(), top_z = -bottom_z;
  for (const Eigen::Vector3d& c : Corners(block)) {
    bottom_z = std::min(bottom_z, c.z());
    top_z = std::max(top_z, c.z());
  }
  for (size_t j = 0; j < blocks.size(); ++j) {
    if (static_cast<int>(j) == index) continue;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Eigen::Vector3d& c : Corners(blocks[j])) {
      lo = std::min(lo, c.z());
      hi = std::max(hi, c.z());
    }
    // beside: reaching above the block's bottom and below its top (a block under it is its support)
    const bool beside = hi > bottom_z + settings.contact_tolerance_m && lo < top_z - settings.contact_tolerance_m;
    if (beside && SilhouetteGap_m(Silhouette(block), Silhouette(blocks[j])) <= settings.touch_m) {
      out.push_back(static_cast<int>(j));
    }
  }
  return out;
}

}  // namespace pushtamp::scene
