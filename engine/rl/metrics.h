#pragma once

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iosfwd>
#include <string>
#include <vector>

#include "engine/rl/trainer.h"

namespace pushtamp::rl {

// metrics.csv: a header, then one row per update (flushed, so a killed run keeps its rows)
class MetricsCsv {
 public:
  // append keeps the rows already there (a resumed run); otherwise the file starts anew
  MetricsCsv(const std::filesystem::path& path, bool append);
  void write(const UpdateMetrics& m);
  static std::string header();

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

struct PlotOptions {
  std::string title;
  std::string x_label = "environment steps";
  std::string y_label;
  double threshold = std::nan("");  // drawn as a dashed line when finite
  int width_px = 900;
  int height_px = 560;
};

// a learning curve as png (axes, ticks, labels, title); throws Error naming the file on failure
void PlotLearningCurve(const std::filesystem::path& path, const std::vector<double>& x, const std::vector<double>& y,
                       const PlotOptions& options);

// tick positions: about `target` round numbers (1, 2, 5 x 10^k steps) covering [lo, hi]
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

// one terminal line redrawn in place: [#####.....] 45% 90000/200000 | return 312.4 | 5400 steps/s | eta 20s
class ProgressBar {
 public:
  ProgressBar(std::ostream& out, int64_t total, bool enabled, int width = 30);
  void update(int64_t done, const std::string& info);
  void finish();
  // the text of one redraw, without the carriage return (for tests)
  std::string render(int64_t done, const std::string& info, double elapsed_s) const;

 private:
  std::ostream& out_;
  int64_t total_;
  bool enabled_;
  int width_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace pushtamp::rl
