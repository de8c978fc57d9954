#include "ui/panels/image_overlay.h"

#include <algorithm>

#include <imgui.h>

#include "ui/panel.h"

namespace pushtamp::ui {

void FillCell(const StudioState& state, const ImageOnScreen& image, const Eigen::Vector2i& cell,
              const Eigen::Vector4f& rgba) {
  const Eigen::Vector2f a = image.ToScreen(state.grid.CellMin(cell.x(), cell.y()));
  const Eigen::Vector2f b = image.ToScreen(state.grid.CellMax(cell.x(), cell.y()));
  ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(std::min(a.x(), b.x()), std::min(a.y(), b.y())),
                                            ImVec2(std::max(a.x(), b.x()), std::max(a.y(), b.y())), ToImColour(rgba));
}

void DrawGridOverlay(const StudioState& state, const ImageOnScreen& image, bool cells) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const PushGrid& grid = state.grid;
  const ImU32 c = ToImColour(state.config.Colour("grid"));
  const Eigen::Vector2d lo = grid.origin_xy_m, hi = grid.MaxCorner();
  for (int i = 0; i <= grid.nx; ++i) {
    const double x = lo.x() + i * grid.cell_m.x();
    const Eigen::Vector2f a = image.ToScreen({x, lo.y()}), b = image.ToScreen({x, hi.y()});
    dl->AddLine(ImVec2(a.x(), a.y()), ImVec2(b.x(), b.y()), c, 1.0f);
  }
  for (int j = 0; j <= grid.ny; ++j) {
    const double y = lo.y() + j * grid.cell_m.y();
    const Eigen::Vector2f a = image.ToScreen({lo.x(), y}), b = image.ToScreen({hi.x(), y});
    dl->AddLine(ImVec2(a.x(), a.y()), ImVec2(b.x(), b.y()), c, 1.0f);
  }
  if (!cells) return;
  if (state.hovered_cell) FillCell(state, image, *state.hovered_cell, Eigen::Vector4f(1, 1, 1, 0.35f));
  if (state.push_start) FillCell(state, image, *state.push_start, state.config.Colour("start_cell"));
  if (state.push_end) FillCell(state, image, *state.push_end, state.config.Colour("end_cell"));
  if (state.push_start && state.push_end) {
    DrawPushArrow(state, image, *state.push_start, *state.push_end, state.config.Colour("arrow"));
  }
}

void DrawPushArrow(const StudioState& state, const ImageOnScreen& image, const Eigen::Vector2i& start,
                   const Eigen::Vector2i& end, const Eigen::Vector4f& rgba, float thickness) {
  if (start == end) return;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 c = ToImColour(rgba);
  const Eigen::Vector2f a = image.ToScreen(state.grid.CellCentre(start.x(), start.y()));
  const Eigen::Vector2f b = image.ToScreen(state.grid.CellCentre(end.x(), end.y()));
  const Eigen::Vector2f d = (b - a).normalized();
  const Eigen::Vector2f n(-d.y(), d.x());
  const float head = std::min(14.0f * thickness / 3.0f, 0.6f * (b - a).norm());
  const Eigen::Vector2f base = b - head * d;
  dl->AddLine(ImVec2(a.x(), a.y()), ImVec2(base.x(), base.y()), c, thickness);
  const Eigen::Vector2f l = base + 0.5f * head * n, r = base - 0.5f * head * n;
  dl->AddTriangleFilled(ImVec2(b.x(), b.y()), ImVec2(l.x(), l.y()), ImVec2(r.x(), r.y()), c);
}

}  // namespace pushtamp::ui
