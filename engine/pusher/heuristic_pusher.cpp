#include "engine/pusher/heuristic_pusher.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Core>
#include <opencv2/imgproc.hpp>

#include "engine/common/error.h"

namespace pushtamp::pusher {

namespace {

// the fine square raster the clearances are measured on
constexpr double kFineCell_m = 0.002;

struct Piece {
  std::vector<Eigen::Vector2d> points_W;  // centres of its object-image cells
  Eigen::Vector2d centroid_W = Eigen::Vector2d::Zero();
  int cluster = 0;
  bool merged = false;     // bigger than one block: blocks that touch
  bool troubled = false;   // in a cluster, merged or near a wall
};

// the bin interior on a square raster: cell (r, c) covers x from x_min + r * cell, y from y_min + c * cell
struct FineRaster {
  Eigen::Vector2d min_W;
  int rows = 0, cols = 0;
  bool Index(const Eigen::Vector2d& p_W, int* r, int* c) const {
    *r = static_cast<int>(std::floor((p_W.x() - min_W.x()) / kFineCell_m));
    *c = static_cast<int>(std::floor((p_W.y() - min_W.y()) / kFineCell_m));
    return *r >= 0 && *c >= 0 && *r < rows && *c < cols;
  }
};

std::string Why(const Eigen::Vector2d& centroid_W, double moved_m, double clearance_m) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "piece at (%.3f, %.3f) moved %.0f mm, clearance then %.0f mm", centroid_W.x(),
                centroid_W.y(), moved_m * 1e3, clearance_m * 1e3);
  return buf;
}

}  // namespace

HeuristicPusher::HeuristicPusher(const PusherGeometry& geometry, HeuristicOptions options)
    : geometry_(geometry), options_(std::move(options)) {
  if (options_.directions < 4) throw Error("heuristic pusher: directions must be >= 4");
}

std::vector<PushProposal> HeuristicPusher::Propose(const cv::Mat& objects, int k) {
  const perception::GridSpec& grid = geometry_.object_grid;
  if (objects.type() != CV_8U || objects.rows != grid.rows || objects.cols != grid.cols) {
    throw Error("heuristic pusher: expected a " + std::to_string(grid.rows) + " x " + std::to_string(grid.cols) +
                " CV_8U object image");
  }
  const HeuristicOptions& o = options_;
  const double half_cell_m = 0.5 * std::max(grid.cell_dx_m(), grid.cell_dy_m());

  // connected pieces of the image
  cv::Mat labels, stats, centroids;
  const int n_labels = cv::connectedComponentsWithStats(objects, labels, stats, centroids, 8, CV_32S);
  std::vector<Piece> pieces;
  std::vector<int> piece_of_label(static_cast<size_t>(n_labels), -1);
  for (int l = 1; l < n_labels; ++l) {
    if (stats.at<int>(l, cv::CC_STAT_AREA) < o.min_piece_px) continue;
    piece_of_label[static_cast<size_t>(l)] = static_cast<int>(pieces.size());
    pieces.emplace_back();
  }
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      const int p = piece_of_label[static_cast<size_t>(labels.at<int>(r, c))];
      if (p >= 0) pieces[static_cast<size_t>(p)].points_W.push_back(grid.CellCentre(r, c));
    }
  }
  if (pieces.empty()) return {};
  const double block_area_m2 = geometry_.block_edge_m * geometry_.block_edge_m;
  for (Piece& p : pieces) {
    for (const auto& q : p.points_W) p.centroid_W += q;
    p.centroid_W /= static_cast<double>(p.points_W.size());
    p.merged = static_cast<double>(p.points_W.size()) * grid.cell_area_m2() > 1.5 * block_area_m2;
  }

  // the fine raster over the bin interior, every piece drawn with its label
  FineRaster fine;
  fine.min_W = geometry_.bin.center_xy_m - 0.5 * geometry_.bin.inner_size_m;
  fine.rows = static_cast<int>(std::ceil(geometry_.bin.inner_size_m.x() / kFineCell_m));
  fine.cols = static_cast<int>(std::ceil(geometry_.bin.inner_size_m.y() / kFineCell_m));
  cv::Mat owner(fine.rows, fine.cols, CV_32S, cv::Scalar(-1));
  for (size_t i = 0; i < pieces.size(); ++i) {
    for (const Eigen::Vector2d& q : pieces[i].points_W) {
      int r0, c0, r1, c1;
      fine.Index(q - Eigen::Vector2d(grid.cell_dx_m(), grid.cell_dy_m()) / 2, &r0, &c0);
      fine.Index(q + Eigen::Vector2d(grid.cell_dx_m(), grid.cell_dy_m()) / 2, &r1, &c1);
      for (int r = std::max(r0, 0); r < std::min(r1 + 1, fine.rows); ++r) {
        for (int c = std::max(c0, 0); c < std::min(c1 + 1, fine.cols); ++c) owner.at<int>(r, c) = static_cast<int>(i);
      }
    }
  }
  // distance (m) from each fine cell to the nearest piece other than i, or to a wall
  auto clearance_map = [&](int i) {
    cv::Mat free(fine.rows + 2, fine.cols + 2, CV_8U, cv::Scalar(0));
    cv::Mat inner = free(cv::Rect(1, 1, fine.cols, fine.rows));
    for (int r = 0; r < fine.rows; ++r) {
      for (int c = 0; c < fine.cols; ++c) {
        const int who = owner.at<int>(r, c);
        inner.at<uint8_t>(r, c) = (who < 0 || who == i) ? 255 : 0;
      }
    }
    cv::Mat dist;
    cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    return cv::Mat(dist(cv::Rect(1, 1, fine.cols, fine.rows)) * kFineCell_m);
  };

  // clusters: pieces closer than jam_gap_m (union-find over pairs)
  std::vector<int> parent(pieces.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x) x = parent[static_cast<size_t>(x)];
    return x;
  };
  std::vector<cv::Mat> clearances;
  for (size_t i = 0; i < pieces.size(); ++i) clearances.push_back(clearance_map(static_cast<int>(i)));
  // near a wall: a finger may not fit between
  for (size_t i = 0; i < pieces.size(); ++i) {
    double nearest_wall = 1e9;
    for (const Eigen::Vector2d& q : pieces[i].points_W) {
      const Eigen::Vector2d lo = q - fine.min_W, hi = fine.min_W + geometry_.bin.inner_size_m - q;
      nearest_wall = std::min({nearest_wall, lo.x(), lo.y(), hi.x(), hi.y()});
    }
    pieces[i].troubled = pieces[i].merged || nearest_wall - half_cell_m < o.jam_gap_m;
  }
  for (size_t i = 0; i < pieces.size(); ++i) {
    for (size_t j = i + 1; j < pieces.size(); ++j) {
      // the gap between i and j, cell centre to cell centre less a cell
      double gap = 1e9;
      for (const Eigen::Vector2d& a : pieces[i].points_W) {
        for (const Eigen::Vector2d& b : pieces[j].points_W) gap = std::min(gap, (a - b).squaredNorm());
      }
      gap = std::sqrt(gap) - 2 * half_cell_m;
      if (gap < o.jam_gap_m) {
        parent[static_cast<size_t>(root(static_cast<int>(i)))] = root(static_cast<int>(j));
        pieces[i].troubled = pieces[j].troubled = true;
      }
    }
  }
  // each piece's way out: away from the centre of its cluster
  std::vector<Eigen::Vector2d> cluster_sum(pieces.size(), Eigen::Vector2d::Zero());
  std::vector<int> cluster_size(pieces.size(), 0);
  for (size_t i = 0; i < pieces.size(); ++i) {
    pieces[i].cluster = root(static_cast<int>(i));
    cluster_sum[static_cast<size_t>(pieces[i].cluster)] += pieces[i].centroid_W;
    ++cluster_size[static_cast<size_t>(pieces[i].cluster)];
  }
  std::vector<Eigen::Vector2d> away(pieces.size(), Eigen::Vector2d::Zero());
  for (size_t i = 0; i < pieces.size(); ++i) {
    const auto c = static_cast<size_t>(pieces[i].cluster);
    if (cluster_size[c] < 2) continue;
    const Eigen::Vector2d d = pieces[i].centroid_W - cluster_sum[c] / cluster_size[c];
    if (d.norm() > 1e-6) away[i] = d.normalized();
  }

  // candidate pushes
  const push::PushGrid& pg = geometry_.push_grid;
  const Eigen::Vector2d bin_lo = fine.min_W, bin_hi = fine.min_W + geometry_.bin.inner_size_m;
  auto to_cell = [&](const Eigen::Vector2d& p, int* i, int* j) {
    const Eigen::Vector2d f = (p - pg.origin_xy_m) / pg.cell_m;
    *i = static_cast<int>(std::lround(f.x()));
    *j = static_cast<int>(std::lround(f.y()));
    return *i >= 0 && *j >= 0 && *i < pg.cells_x && *j < pg.cells_y;
  };
  std::vector<PushProposal> candidates;
  for (size_t pi = 0; pi < pieces.size(); ++pi) {
    const Piece& piece = pieces[pi];
    std::vector<double> offsets = {0.0};
    if (piece.merged) offsets = {0.0, -0.025, 0.025};
    for (int di = 0; di < o.directions; ++di) {
      const double angle = 2 * M_PI * di / o.directions;
      const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
      const Eigen::Vector2d n(-u.y(), u.x());
      double behind = -1e9;
      for (const Eigen::Vector2d& q : piece.points_W) behind = std::max(behind, -(q - piece.centroid_W).dot(u));
      behind += half_cell_m;
      for (double offset : offsets) {
        for (double distance : o.push_distances_m) {
          const Eigen::Vector2d c = piece.centroid_W + offset * n;
          const Eigen::Vector2d s = c - u * (behind + o.start_gap_m);
          const Eigen::Vector2d e = s + u * (o.start_gap_m - o.finger_front_m + distance);
          int si, sj, ei, ej;
          if (!to_cell(s, &si, &sj) || !to_cell(e, &ei, &ej)) continue;
          if (si == ei && sj == ej) continue;
          // the push as the grid gives it
          const Eigen::Vector2d sq = pg.CellCentre(si, sj), eq = pg.CellCentre(ei, ej);
          const double length = (eq - sq).norm();
          const Eigen::Vector2d uq = (eq - sq) / length, nq(-uq.y(), uq.x());
          // room for the fingers to come down at the start: inside the walls, on no piece
          bool room = true;
          const double along = o.finger_front_m + 0.004, across = o.finger_half_width_m + 0.002;
          for (double a = -along; a <= along + 1e-9 && room; a += kFineCell_m) {
            for (double b = -across; b <= across + 1e-9 && room; b += kFineCell_m) {
              const Eigen::Vector2d p = sq + a * uq + b * nq;
              if ((p - bin_lo).minCoeff() < o.wall_margin_m || (bin_hi - p).minCoeff() < o.wall_margin_m) room = false;
              int r, cc;
              if (room && fine.Index(p, &r, &cc) && owner.at<int>(r, cc) >= 0) room = false;
            }
          }
          if (!room) continue;
          // the first piece the fingers meet along the line must be this one
          double contact = 1e9;
          int first = -1;
          for (size_t pj = 0; pj < pieces.size(); ++pj) {
            for (const Eigen::Vector2d& q : pieces[pj].points_W) {
              const Eigen::Vector2d d = q - sq;
              if (std::abs(d.dot(nq)) > o.finger_half_width_m) continue;
              const double t = d.dot(uq) - half_cell_m;
              if (t >= 0 && t < contact) {
                contact = t;
                first = static_cast<int>(pj);
              }
            }
          }
          if (first != static_cast<int>(pi)) continue;
          const double moved = length + o.finger_front_m - contact;
          if (moved < 0.01) continue;
          // clearance of the moved piece to the rest and to the walls
          double clearance = 1e9;
          bool hits_wall = false;
          for (const Eigen::Vector2d& q : piece.points_W) {
            const Eigen::Vector2d p = q + uq * moved;
            const double wall = std::min((p - bin_lo).minCoeff(), (bin_hi - p).minCoeff()) - half_cell_m;
            if (wall < 0.003) hits_wall = true;
            int r, cc;
            const double other = fine.Index(p, &r, &cc) ? clearances[pi].at<float>(r, cc) - half_cell_m : 0.0;
            clearance = std::min({clearance, wall, other});
          }
          if (hits_wall) continue;
          PushProposal proposal;
          proposal.action = {si, sj, ei, ej};
          proposal.score = 10.0 * std::min(clearance, 0.04) - 0.5 * moved + (piece.troubled ? 1.0 : 0.0) +
                           0.05 * std::max(0.0, uq.dot(away[pi]));
          proposal.why = Why(piece.centroid_W, moved, clearance);
          if (piece.troubled) proposal.why += piece.merged ? " (touching blocks)" : " (jammed or near a wall)";
          candidates.push_back(proposal);
        }
      }
    }
  }
  // best first, one proposal per action
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const PushProposal& a, const PushProposal& b) { return a.score > b.score; });
  std::vector<PushProposal> out;
  for (const PushProposal& c : candidates) {
    if (static_cast<int>(out.size()) >= k) break;
    if (std::any_of(out.begin(), out.end(), [&](const PushProposal& q) { return q.action == c.action; })) continue;
    out.push_back(c);
  }
  // probabilities: a softmax of the scores over the list
  double total = 0;
  for (PushProposal& p : out) total += (p.probability = std::exp(4.0 * (p.score - out.front().score)));
  for (PushProposal& p : out) p.probability /= total;
  return out;
}

push::PushAction HeuristicPusher::Choose(const cv::Mat& objects, std::mt19937_64&,
                                         const std::vector<push::PushAction>& avoid) {
  for (const PushProposal& p : Propose(objects, static_cast<int>(avoid.size()) + 1)) {
    if (std::find(avoid.begin(), avoid.end(), p.action) == avoid.end()) return p.action;
  }
  // nothing to push: a push of zero length at the grid's centre (it moves nothing)
  const push::PushGrid& g = geometry_.push_grid;
  return {g.cells_x / 2, g.cells_y / 2, g.cells_x / 2, g.cells_y / 2};
}

}  // namespace pushtamp::pusher
