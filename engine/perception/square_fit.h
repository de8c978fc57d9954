#pragma once

// internal to the cube estimator: squares of the known edge fitted to blobs of top cells (a blob
// seen whole, or partly hidden by a higher cube), in the estimator's grid cells
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace pushtamp::perception::internal {

// a square in cell coordinates
struct Square {
  double col = 0, row = 0, yaw = 0;
};

// the four corners of a square of half edge h, as fixed point for fillConvexPoly (shift 4)
constexpr int kShift = 4;
void SquareCorners(const Square& s, double h, const cv::Point& offset, cv::Point* out);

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
double RectYaw(const cv::RotatedRect& r);

// the convex hull of cells on the grid: it is the hull of each row's first and last cell, so
// the hull is taken of those (two a row instead of ~2500 a cube: minAreaRect's own hull of every
// cell was half the estimate's time). the rectangle around it is the rectangle around the cells.
cv::RotatedRect CellsRect(const std::vector<cv::Point2f>& cells);

// k-means of the blob's cells into n groups, deterministic: the first centre is the cell
// farthest from the centroid, each next the cell farthest from the centres so far
std::vector<std::vector<cv::Point2f>> SplitBlob(const std::vector<cv::Point2f>& cells, int n);

// coordinate descent on every square's (col, row, yaw) against the blob, steps halving
struct RefineSteps {
  int levels = 5, passes = 3;
  double position_px = 2.0, yaw_rad = 0.07;
};
void RefineSquares(SquareFit& fit, std::vector<Square>* squares, const RefineSteps& steps);

// a blob partly hidden by higher cubes: cells 1 seen as a top, 2 hidden (possibly cube), 0 no
// cube. the squares' cost: cells they cover that are no cube, seen cells none covers, and cells two
// cover (cubes of one level do not overlap); hidden cells cost nothing either way
class HiddenSquareFit {
 public:
  HiddenSquareFit(const cv::Mat& blob_roi, const cv::Point& offset, double half_edge_px)
      : blob_(blob_roi), offset_(offset), h_(half_edge_px), count_(blob_roi.size(), CV_8U), one_(blob_roi.size(), CV_8U) {
    no_cube_ = blob_ == 0;
    seen_ = blob_ == 1;
  }
  int Cost(const std::vector<Square>& squares) {
    Draw(squares);
    cv::Mat covered = count_ > 0;
    return cv::countNonZero(covered & no_cube_) + cv::countNonZero(~covered & seen_) + cv::countNonZero(count_ > 1);
  }
  // the seen cells no square covers, in roi cells
  std::vector<cv::Point2f> Uncovered(const std::vector<Square>& squares) {
    Draw(squares);
    std::vector<cv::Point2f> out;
    for (int r = 0; r < blob_.rows; ++r) {
      for (int c = 0; c < blob_.cols; ++c) {
        if (seen_.at<std::uint8_t>(r, c) && !count_.at<std::uint8_t>(r, c)) out.emplace_back(static_cast<float>(c), static_cast<float>(r));
      }
    }
    return out;
  }
  double Coverage(const Square& s) {
    Draw({s});
    const int area = cv::countNonZero(count_);
    return area > 0 ? static_cast<double>(cv::countNonZero(count_ & ~no_cube_)) / area : 0.0;
  }
  // the cells a square may cover, within the roi
  cv::Rect Bounds(const Square& s) const {
    const double reach = h_ * M_SQRT2 + 2.0;
    const cv::Rect r(static_cast<int>(std::floor(s.col - reach)) - offset_.x, static_cast<int>(std::floor(s.row - reach)) - offset_.y,
                     static_cast<int>(std::ceil(2.0 * reach)) + 1, static_cast<int>(std::ceil(2.0 * reach)) + 1);
    return r & cv::Rect(0, 0, blob_.cols, blob_.rows);
  }
  // the cost within r alone: two placings that differ only inside r differ in cost by as much
  int LocalCost(const std::vector<Square>& squares, const cv::Rect& r) {
    if (r.area() == 0) return 0;
    cv::Mat count = count_(r), one = one_(r);
    count.setTo(0);
    cv::Point corners[4];
    for (const Square& s : squares) {
      if ((Bounds(s) & r).area() == 0) continue;
      one.setTo(0);
      SquareCorners(s, h_, offset_ + r.tl(), corners);
      cv::fillConvexPoly(one, corners, 4, cv::Scalar(1), cv::LINE_8, kShift);
      count += one;
    }
    const cv::Mat covered = count > 0;
    return cv::countNonZero(covered & no_cube_(r)) + cv::countNonZero(~covered & seen_(r)) + cv::countNonZero(count > 1);
  }

 private:
  void Draw(const std::vector<Square>& squares) {
    count_.setTo(0);
    cv::Point corners[4];
    for (const Square& s : squares) {
      one_.setTo(0);
      SquareCorners(s, h_, offset_, corners);
      cv::fillConvexPoly(one_, corners, 4, cv::Scalar(1), cv::LINE_8, kShift);
      count_ += one_;
    }
  }
  cv::Mat blob_, no_cube_, seen_;
  cv::Point offset_;
  double h_;
  cv::Mat count_, one_;
};

// RefineSquares for a partly hidden blob: each step's cost change is counted only where the moved
// square was or is (a blob of many touching cubes is large, its cubes small); only >= 0 moves that
// square alone
void RefineHidden(HiddenSquareFit& fit, std::vector<Square>* squares, const RefineSteps& steps, int only = -1);

// the largest 8-connected patch of cells (in a roi of the given size), thin slivers opened away
std::vector<cv::Point2f> LargestPatch(const std::vector<cv::Point2f>& cells, const cv::Size& size);

}  // namespace pushtamp::perception::internal
