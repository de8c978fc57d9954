#include "engine/hybrid/contact_sheet.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace pushtamp::hybrid {

namespace {

const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGreen(40, 180, 60), kRed(220, 50, 40);

// a caption strip above an image
cv::Mat Captioned(const cv::Mat& image, const std::string& caption, double size = 0.45) {
  const int strip = 22;
  cv::Mat out(image.rows + strip, image.cols, CV_8UC3, kWhite);
  image.copyTo(out(cv::Rect(0, strip, image.cols, image.rows)));
  cv::putText(out, caption, {4, strip - 7}, cv::FONT_HERSHEY_SIMPLEX, size, kBlack, 1, cv::LINE_AA);
  return out;
}

}  // namespace

cv::Mat PushPanel(const cv::Mat& objects, const perception::GridSpec& grid, const push::PushGrid& push_grid,
                  const pusher::EpisodePush* push, const std::string& caption, int scale) {
  cv::Mat big, rgb;
  cv::resize(objects * 255, big, {}, scale, scale, cv::INTER_NEAREST);
  cv::cvtColor(big, rgb, cv::COLOR_GRAY2RGB);
  if (push) {
    int r0, c0, r1, c1;
    const bool a = grid.CellOf(push_grid.CellCentre(push->action.sx, push->action.sy), &r0, &c0);
    const bool b = grid.CellOf(push_grid.CellCentre(push->action.ex, push->action.ey), &r1, &c1);
    if (a && b) {
      cv::arrowedLine(rgb, {c0 * scale + scale / 2, r0 * scale + scale / 2}, {c1 * scale + scale / 2, r1 * scale + scale / 2},
                      push->valid ? kGreen : kRed, 2, cv::LINE_AA, 0, 0.2);
    }
  }
  cv::rectangle(rgb, {0, 0}, {rgb.cols - 1, rgb.rows - 1}, cv::Scalar(160, 160, 160), 1);
  return Captioned(rgb, caption);
}

cv::Mat ContactSheet(const cv::Mat& start_objects, const std::vector<pusher::EpisodePush>& pushes,
                     const perception::GridSpec& grid, const push::PushGrid& push_grid, const cv::Mat& final_view,
                     const std::string& title, int per_row) {
  // the start, then the observation after each push with that push drawn on it
  // each panel shows the push made from it: "start, push 1 valid", "after 1 (unsolvable), push 2 invalid", ...
  auto next = [&](size_t i) {
    if (i >= pushes.size()) return std::string();
    return ", push " + std::to_string(i + 1) + (pushes[i].valid ? " valid" : " invalid");
  };
  std::vector<cv::Mat> panels;
  panels.push_back(PushPanel(start_objects, grid, push_grid, pushes.empty() ? nullptr : &pushes.front(), "start" + next(0)));
  for (size_t i = 0; i < pushes.size(); ++i) {
    const pusher::EpisodePush& p = pushes[i];
    const std::string verdict = !p.solver_called                         ? ""
                                : p.solve_status == StepStatus::SOLVED ? " (solvable)"
                                                                       : " (unsolvable)";
    panels.push_back(PushPanel(p.objects_after, grid, push_grid, i + 1 < pushes.size() ? &pushes[i + 1] : nullptr,
                               "after " + std::to_string(i + 1) + verdict + next(i + 1)));
  }
  per_row = std::max(1, per_row);
  const int w = panels.front().cols, h = panels.front().rows, gap = 6;
  const int rows = static_cast<int>((panels.size() + static_cast<size_t>(per_row) - 1) / static_cast<size_t>(per_row));
  const int grid_w = per_row * (w + gap) + gap;
  cv::Mat sheet(rows * (h + gap) + gap, grid_w, CV_8UC3, kWhite);
  for (size_t i = 0; i < panels.size(); ++i) {
    const int r = static_cast<int>(i) / per_row, c = static_cast<int>(i) % per_row;
    panels[i].copyTo(sheet(cv::Rect(gap + c * (w + gap), gap + r * (h + gap), w, h)));
  }
  // the final scene below, scaled to the sheet's width
  cv::Mat view;
  if (!final_view.empty()) {
    const double s = static_cast<double>(grid_w - 2 * gap) / final_view.cols;
    cv::resize(final_view, view, {}, s, s, cv::INTER_AREA);
    view = Captioned(view, "after execution");
  }
  const int title_h = 30;
  cv::Mat out(title_h + sheet.rows + (view.empty() ? 0 : view.rows + gap), grid_w, CV_8UC3, kWhite);
  cv::putText(out, title, {gap, 21}, cv::FONT_HERSHEY_SIMPLEX, 0.55, kBlack, 1, cv::LINE_AA);
  sheet.copyTo(out(cv::Rect(0, title_h, sheet.cols, sheet.rows)));
  if (!view.empty()) view.copyTo(out(cv::Rect(gap, title_h + sheet.rows, view.cols, view.rows)));
  return out;
}

}  // namespace pushtamp::hybrid
