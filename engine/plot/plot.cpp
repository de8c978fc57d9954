#include "engine/plot/plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <plplot/plstream.h>

#include "engine/common/error.h"

namespace pushtamp::plot {

namespace {

// colour map 0 entries set up in SavePng
int Index(Colour c) { return 2 + static_cast<int>(c); }

void Fit(const std::vector<Panel>::value_type& panel, double* x_lo, double* x_hi, double* y_lo, double* y_hi) {
  double xl = std::numeric_limits<double>::infinity(), xh = -xl, yl = xl, yh = -xl;
  for (const Series& s : panel.series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xl = std::min(xl, s.x[i]);
      xh = std::max(xh, s.x[i]);
      yl = std::min(yl, i < s.y_low.size() ? s.y_low[i] : s.y[i]);
      yh = std::max(yh, i < s.y_high.size() ? s.y_high[i] : s.y[i]);
    }
  }
  if (!std::isfinite(xl)) xl = 0, xh = 1, yl = 0, yh = 1;
  if (xh <= xl) xh = xl + 1;
  if (yh <= yl) yh = yl + 1;
  const double pad = 0.05 * (yh - yl);
  *x_lo = panel.x_lo < panel.x_hi ? panel.x_lo : xl;
  *x_hi = panel.x_lo < panel.x_hi ? panel.x_hi : xh;
  *y_lo = panel.y_lo < panel.y_hi ? panel.y_lo : yl - pad;
  *y_hi = panel.y_lo < panel.y_hi ? panel.y_hi : yh + pad;
}

}  // namespace

void SavePng(const std::filesystem::path& path, const std::vector<Panel>& panels, int columns, int width_px,
             int height_px) {
  if (panels.empty()) throw FileError(path.string(), "plot: no panels");
  columns = std::max(1, columns);
  const int rows = static_cast<int>((panels.size() + static_cast<size_t>(columns) - 1) / static_cast<size_t>(columns));
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    auto pls = std::make_unique<plstream>();
    pls->sdev("pngcairo");
    pls->sfnam(tmp.c_str());
    pls->spage(0, 0, width_px, height_px, 0, 0);
    // white background, black text and axes, then the series colours
    pls->scol0(0, 255, 255, 255);
    pls->scol0(1, 0, 0, 0);
    const int rgb[7][3] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {255, 127, 14},
                           {148, 103, 189}, {127, 127, 127}, {0, 0, 0}};
    for (int i = 0; i < 7; ++i) pls->scol0(2 + i, rgb[i][0], rgb[i][1], rgb[i][2]);
    pls->ssub(columns, rows);
    pls->init();
    for (const Panel& panel : panels) {
      pls->adv(0);
      if (panel.legend_outside) {
        pls->vpor(0.09, 0.62, 0.12, 0.9);
      } else {
        pls->vsta();
      }
      double x_lo, x_hi, y_lo, y_hi;
      Fit(panel, &x_lo, &x_hi, &y_lo, &y_hi);
      pls->col0(1);
      pls->schr(0, 0.9);
      pls->wind(x_lo, x_hi, y_lo, y_hi);
      pls->col0(Index(Colour::kGrey));  // grid lines
      pls->box("g", 0, 0, "g", 0, 0);
      pls->col0(1);
      pls->box("bcnst", 0, 0, "bcnstv", 0, 0);
      pls->lab(panel.x_label.c_str(), panel.y_label.c_str(), panel.title.c_str());
      std::vector<PLINT> opts, line_colours, line_styles, symbol_colours, symbol_numbers, text_colours;
      std::vector<PLFLT> line_widths, symbol_scales;
      std::vector<const char*> texts, symbols;
      for (const Series& s : panel.series) {
        const int n = static_cast<int>(std::min(s.x.size(), s.y.size()));
        if (n == 0) continue;
        std::vector<PLFLT> x(s.x.begin(), s.x.begin() + n), y(s.y.begin(), s.y.begin() + n);
        pls->col0(Index(s.colour));
        pls->width(2.0);
        pls->lsty(s.dashed ? 2 : 1);
        if (s.line && n > 1) pls->line(n, x.data(), y.data());
        pls->lsty(1);
        if (s.markers) pls->poin(n, x.data(), y.data(), 17);
        if (static_cast<int>(s.y_low.size()) >= n && static_cast<int>(s.y_high.size()) >= n) {
          std::vector<PLFLT> lo(s.y_low.begin(), s.y_low.begin() + n), hi(s.y_high.begin(), s.y_high.begin() + n);
          pls->width(1.0);
          pls->erry(n, x.data(), lo.data(), hi.data());
        }
        pls->width(1.0);
        if (!s.label.empty()) {
          opts.push_back((s.line ? PL_LEGEND_LINE : 0) | (s.markers ? PL_LEGEND_SYMBOL : 0));
          line_colours.push_back(Index(s.colour));
          line_styles.push_back(s.dashed ? 2 : 1);
          line_widths.push_back(2.0);
          symbol_colours.push_back(Index(s.colour));
          symbol_scales.push_back(1.0);
          symbol_numbers.push_back(1);
          symbols.push_back("#(728)");
          text_colours.push_back(1);
          texts.push_back(s.label.c_str());
        }
      }
      if (panel.legend && !texts.empty()) {
        PLFLT w, h;
        pls->col0(1);
        const PLINT position = panel.legend_outside ? PL_POSITION_OUTSIDE | PL_POSITION_RIGHT
                                                    : PL_POSITION_INSIDE | PL_POSITION_BOTTOM | PL_POSITION_RIGHT;
        pls->legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, 0.02, 0.0, 0.08, 0, 1, 1, 0, 0,
                    static_cast<PLINT>(texts.size()), opts.data(),
                    1.0, 0.8, 2.0, 0.0, text_colours.data(), texts.data(), nullptr, nullptr, nullptr, nullptr,
                    line_colours.data(), line_styles.data(), line_widths.data(), symbol_colours.data(),
                    symbol_scales.data(), symbol_numbers.data(), symbols.data());
      }
    }
  }  // plstream's destructor closes the file
  std::error_code ec;
  if (!std::filesystem::exists(tmp) || std::filesystem::file_size(tmp, ec) == 0) {
    throw FileError(path.string(), "plot: plplot wrote nothing (is plplot-driver-cairo installed?)");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw FileError(path.string(), "plot: cannot move the finished png into place: " + ec.message());
}

}  // namespace pushtamp::plot
