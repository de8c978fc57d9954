#include "engine/rl/metrics.h"

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/common/error.h"
#include "engine/common/png.h"

namespace pushtamp::rl {

std::string MetricsCsv::header() {
  return "update,global_step,episodes,window_episodes,mean_return,mean_length,success_rate,policy_loss,value_loss,"
         "entropy,approx_kl,clip_fraction,explained_variance,learning_rate,epochs,steps_per_s,wall_s";
}

MetricsCsv::MetricsCsv(const std::filesystem::path& path, bool append) : path_(path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const bool had_rows = append && std::filesystem::exists(path) && std::filesystem::file_size(path) > 0;
  out_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!out_) throw FileError(path.string(), "cannot open metrics file for writing");
  if (!had_rows) out_ << header() << '\n';
  out_.flush();
}

void MetricsCsv::write(const UpdateMetrics& m) {
  out_ << m.update << ',' << m.global_step << ',' << m.episodes << ',' << m.window_episodes << ',' << std::setprecision(7)
       << m.mean_return << ',' << m.mean_length << ',' << m.success_rate << ',' << m.ppo.policy_loss << ','
       << m.ppo.value_loss << ',' << m.ppo.entropy << ',' << m.ppo.approx_kl << ',' << m.ppo.clip_fraction << ','
       << m.ppo.explained_variance << ',' << m.ppo.learning_rate << ',' << m.ppo.epochs << ',' << std::setprecision(6)
       << m.steps_per_s << ',' << m.wall_s << '\n';
  out_.flush();
  if (!out_) throw FileError(path_.string(), "write failed");
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo)) hi = lo + 1.0;
  const double raw = (hi - lo) / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

namespace {

std::string TickLabel(double v) {
  std::ostringstream s;
  const double a = std::abs(v);
  if (a >= 1e6) {
    s << std::setprecision(3) << v / 1e6 << "M";
  } else if (a >= 1e3 && std::fmod(a, 100.0) == 0.0) {
    s << std::setprecision(4) << v / 1e3 << "k";
  } else {
    s << std::setprecision(4) << v;
  }
  return s.str();
}

}  // namespace

void PlotLearningCurve(const std::filesystem::path& path, const std::vector<double>& x, const std::vector<double>& y,
                       const PlotOptions& o) {
  if (x.size() != y.size()) throw Error("learning curve: x and y differ in length");
  const int w = o.width_px, h = o.height_px;
  const int left = 90, right = 30, top = 50, bottom = 70;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar black(0, 0, 0), grey(220, 220, 220), blue(180, 90, 20), red(40, 40, 200);
  const int font = cv::FONT_HERSHEY_SIMPLEX;

  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (!x.empty()) {
    x0 = std::min(0.0, *std::min_element(x.begin(), x.end()));
    x1 = *std::max_element(x.begin(), x.end());
    y0 = std::min(0.0, *std::min_element(y.begin(), y.end()));
    y1 = *std::max_element(y.begin(), y.end());
  }
  if (std::isfinite(o.threshold)) {
    y0 = std::min(y0, o.threshold);
    y1 = std::max(y1, o.threshold);
  }
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;
  const std::vector<double> xt = NiceTicks(x0, x1), yt = NiceTicks(y0, y1);
  x0 = std::min(x0, xt.front());
  x1 = std::max(x1, xt.back());
  y0 = std::min(y0, yt.front());
  y1 = std::max(y1, yt.back());
  const auto px = [&](double v) { return left + static_cast<int>(std::lround((v - x0) / (x1 - x0) * (w - left - right))); };
  const auto py = [&](double v) { return h - bottom - static_cast<int>(std::lround((v - y0) / (y1 - y0) * (h - top - bottom))); };

  // grid and ticks
  for (double t : xt) {
    cv::line(img, {px(t), top}, {px(t), h - bottom}, grey, 1);
    cv::line(img, {px(t), h - bottom}, {px(t), h - bottom + 6}, black, 1);
    const std::string label = TickLabel(t);
    int base = 0;
    const cv::Size sz = cv::getTextSize(label, font, 0.45, 1, &base);
    cv::putText(img, label, {px(t) - sz.width / 2, h - bottom + 22}, font, 0.45, black, 1, cv::LINE_AA);
  }
  for (double t : yt) {
    cv::line(img, {left, py(t)}, {w - right, py(t)}, grey, 1);
    cv::line(img, {left - 6, py(t)}, {left, py(t)}, black, 1);
    const std::string label = TickLabel(t);
    int base = 0;
    const cv::Size sz = cv::getTextSize(label, font, 0.45, 1, &base);
    cv::putText(img, label, {left - 10 - sz.width, py(t) + sz.height / 2}, font, 0.45, black, 1, cv::LINE_AA);
  }
  // axes
  cv::line(img, {left, h - bottom}, {w - right, h - bottom}, black, 1);
  cv::line(img, {left, top}, {left, h - bottom}, black, 1);
  // threshold
  if (std::isfinite(o.threshold)) {
    for (int xx = left; xx < w - right; xx += 12) {
      cv::line(img, {xx, py(o.threshold)}, {std::min(xx + 6, w - right), py(o.threshold)}, red, 1, cv::LINE_AA);
    }
    cv::putText(img, "target " + TickLabel(o.threshold), {w - right - 110, py(o.threshold) - 6}, font, 0.45, red, 1,
                cv::LINE_AA);
  }
  // curve
  std::vector<cv::Point> pts;
  for (size_t i = 0; i < x.size(); ++i) pts.emplace_back(px(x[i]), py(y[i]));
  if (pts.size() >= 2) cv::polylines(img, pts, false, blue, 2, cv::LINE_AA);
  if (pts.size() == 1) cv::circle(img, pts[0], 3, blue, -1);
  // labels and title
  {
    int base = 0;
    const cv::Size sz = cv::getTextSize(o.x_label, font, 0.55, 1, &base);
    cv::putText(img, o.x_label, {left + (w - left - right - sz.width) / 2, h - 20}, font, 0.55, black, 1, cv::LINE_AA);
    const cv::Size tz = cv::getTextSize(o.title, font, 0.65, 1, &base);
    cv::putText(img, o.title, {(w - tz.width) / 2, 30}, font, 0.65, black, 1, cv::LINE_AA);
    // the y label, drawn horizontally then rotated onto the left margin
    const cv::Size yz = cv::getTextSize(o.y_label, font, 0.55, 1, &base);
    cv::Mat label(yz.height + base + 8, yz.width + 8, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(label, o.y_label, {4, yz.height + 4}, font, 0.55, black, 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int ry = std::max(0, top + (h - top - bottom - rotated.rows) / 2);
    if (rotated.rows + ry <= h && rotated.cols + 8 <= left) rotated.copyTo(img(cv::Rect(8, ry, rotated.cols, rotated.rows)));
  }
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  cv::Mat rgb;
  cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  WritePng(path, rgb.cols, rgb.rows, PngFormat::kRgb8, rgb.data, static_cast<int64_t>(rgb.step));
}

ProgressBar::ProgressBar(std::ostream& out, int64_t total, bool enabled, int width)
    : out_(out), total_(std::max<int64_t>(total, 1)), enabled_(enabled), width_(width),
      start_(std::chrono::steady_clock::now()) {}

std::string ProgressBar::render(int64_t done, const std::string& info, double elapsed_s) const {
  const double frac = std::clamp(static_cast<double>(done) / static_cast<double>(total_), 0.0, 1.0);
  const int filled = static_cast<int>(frac * width_);
  std::ostringstream s;
  s << '[' << std::string(static_cast<size_t>(filled), '#') << std::string(static_cast<size_t>(width_ - filled), '.')
    << "] " << std::setw(3) << static_cast<int>(frac * 100.0) << "% " << done << '/' << total_;
  if (!info.empty()) s << " | " << info;
  if (frac > 0.0 && frac < 1.0) s << " | eta " << static_cast<int64_t>(elapsed_s * (1.0 - frac) / frac) << 's';
  return s.str();
}

void ProgressBar::update(int64_t done, const std::string& info) {
  if (!enabled_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  out_ << '\r' << render(done, info, elapsed) << "\x1b[K" << std::flush;
  drawn_ = true;
}

void ProgressBar::finish() {
  if (enabled_ && drawn_) out_ << '\n' << std::flush;
  drawn_ = false;
}

}  // namespace pushtamp::rl
