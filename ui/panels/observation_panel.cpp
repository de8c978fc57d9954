// the observation panel: the binary object and bin images in world proportions, zoomable, with
// the pixel under the mouse and the push grid over them
#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "ui/panel.h"
#include "ui/panels/image_overlay.h"

namespace pushtamp::ui {

namespace {

class ObservationPanel : public Panel {
 public:
  const char* title() const override { return "Observation"; }
  const char* slot() const override { return "observation"; }

  void Draw(StudioState& s, JobQueue&) override {
    if (zoom_ < 0) zoom_ = s.config.zoom;
    s.hovered_pixel.reset();
    ImGui::SetNextItemWidth(120);
    ImGui::SliderFloat("zoom", &zoom_, s.config.zoom_min, s.config.zoom_max, "%.1fx");
    RecordWidget(s, "observation.zoom");
    ImGui::SameLine();
    ImGui::Checkbox("push grid", &grid_);
    RecordWidget(s, "observation.grid");
    const float avail = ImGui::GetContentRegionAvail().x;
    // two images side by side at zoom 1, leaving room for a scrollbar
    const float width = std::floor(0.5f * (avail - 2.0f * ImGui::GetStyle().ItemSpacing.x - 14.0f) * zoom_);
    const perception::Observation& o = s.observation;
    ImGui::BeginChild("##obs", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
    ImGui::BeginGroup();
    ImGui::Text("objects %d x %d (%d set)", o.objects.rows, o.objects.cols,
                o.objects.empty() ? 0 : cv::countNonZero(o.objects));
    DrawImage(s, "objects", s.objects_texture, o.objects, o.object_grid, width);
    ImGui::EndGroup();
    ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::Text("bin %d x %d (%d set)", o.bin.rows, o.bin.cols, o.bin.empty() ? 0 : cv::countNonZero(o.bin));
    DrawImage(s, "bin", s.bin_texture, o.bin, o.bin_grid, width);
    ImGui::EndGroup();
    ImGui::EndChild();
  }

 private:
  void DrawImage(StudioState& s, const std::string& name, const Texture& texture, const cv::Mat& image,
                 const perception::GridSpec& grid, float width_px) {
    const double ex = grid.max_xy_m.x() - grid.min_xy_m.x(), ey = grid.max_xy_m.y() - grid.min_xy_m.y();
    const float w = width_px, h = width_px * static_cast<float>(ex / ey);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    if (texture.empty()) {
      ImGui::Dummy(ImVec2(w, h));
      return;
    }
    ImGui::Image(texture.imgui_id(), ImVec2(w, h));
    RecordWidget(s, "observation." + name);
    const ImageOnScreen on{p0.x, p0.y, w, h, grid.min_xy_m, grid.max_xy_m};
    if (grid_) DrawGridOverlay(s, on, false);
    if (!ImGui::IsItemHovered()) return;
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int col = std::clamp(static_cast<int>((m.x - p0.x) / w * image.cols), 0, image.cols - 1);
    const int row = std::clamp(static_cast<int>((m.y - p0.y) / h * image.rows), 0, image.rows - 1);
    const Eigen::Vector2d xy = grid.CellCentre(row, col);
    const int value = static_cast<int>(image.at<unsigned char>(row, col));
    s.hovered_pixel = HoveredPixel{name, row, col, value, xy};
    ImGui::BeginTooltip();
    ImGui::Text("pixel (row %d, col %d) = %d", row, col, value);
    ImGui::Text("world x %.3f, y %.3f m", xy.x(), xy.y());
    ImGui::EndTooltip();
  }

  float zoom_ = -1.0f;  // the config's until first drawn
  bool grid_ = true;
};

}  // namespace

std::unique_ptr<Panel> MakeObservationPanel() { return std::make_unique<ObservationPanel>(); }

}  // namespace pushtamp::ui
