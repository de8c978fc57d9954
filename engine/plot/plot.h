#pragma once

// line and error-bar charts as png through plplot (debian's libplplot, cairo driver): the
// learning curves and the fig. 9 success plot. not thread-safe (plplot has global state).
#include <filesystem>
#include <string>
#include <vector>

namespace pushtamp::plot {

enum class Colour { kBlue, kRed, kGreen, kOrange, kPurple, kGrey, kBlack };

struct Series {
  std::string label;                 // shown in the legend ("" = not listed)
  std::vector<double> x, y;
  std::vector<double> y_low, y_high;  // error bars where given (same length as x)
  Colour colour = Colour::kBlue;
  bool line = true;
  bool markers = false;
  bool dashed = false;
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  // axis ranges; lo == hi means "fit the data"
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  bool legend = true;
  bool legend_outside = false;  // to the right of the axes (the axes then take 62 % of the width)
};

// panels laid out in `columns` columns, written atomically (temp file, then rename).
// throws pushtamp::Error naming the file when plplot cannot write it
void SavePng(const std::filesystem::path& path, const std::vector<Panel>& panels, int columns = 1,
             int width_px = 900, int height_px = 600);

}  // namespace pushtamp::plot
