// the push grid panel: click a start and an end cell over the object image, execute the push
// through the push backend, see Valid_i / Valid_e / Valid_c and the images before and after
#include <cstdio>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "ui/panel.h"
#include "ui/panels/image_overlay.h"

namespace pushtamp::ui {

namespace {

class PushPanel : public Panel {
 public:
  const char* title() const override { return "Push grid"; }
  const char* slot() const override { return "push"; }

  void Draw(StudioState& s, JobQueue&) override {
    UploadImages(s);
    const bool available = s.push_backend->available();
    if (available) {
      ImGui::TextWrapped("%s", s.push_backend->status().c_str());
    } else {
      StatusText(s, false, s.push_backend->status());
    }
    DrawGrid(s);
    auto cell_text = [](const std::optional<Eigen::Vector2i>& c) {
      if (!c) return std::string("-");
      char text[32];
      std::snprintf(text, sizeof text, "(%d, %d)", c->x(), c->y());
      return std::string(text);
    };
    ImGui::Text("start %s  end %s", cell_text(s.push_start).c_str(), cell_text(s.push_end).c_str());
    // the push runs on a worker; the scene changes when its result lands
    const bool executing = s.executing_push();
    const bool can_execute = available && s.push_start && s.push_end && !executing;
    ImGui::BeginDisabled(!can_execute);
    if (ImGui::Button("Execute")) s.ExecutePush();
    ImGui::EndDisabled();
    RecordWidget(s, "push.execute", can_execute);
    ImGui::SameLine();
    ImGui::BeginDisabled(s.history.empty());
    if (ImGui::Button("Undo")) s.UndoPush();
    ImGui::EndDisabled();
    RecordWidget(s, "push.undo", !s.history.empty());
    ImGui::SameLine();
    if (ImGui::Button("Clear")) s.ClearCells();
    RecordWidget(s, "push.clear");
    if (executing) {
      ImGui::SameLine();
      ImGui::TextDisabled("executing...");
    }
    if (s.last_push) {
      DrawOutcome(s, *s.last_push);
    } else {
      ImGui::TextDisabled("no push executed yet");
    }
  }

 private:
  // the grid over the object image, sized to the panel; click start then end
  void DrawGrid(StudioState& s) {
    const perception::GridSpec& g = s.observation.object_grid;
    const double ex = g.max_xy_m.x() - g.min_xy_m.x(), ey = g.max_xy_m.y() - g.min_xy_m.y();
    // room below the grid for the cells, buttons, three flags and the before / after images
    const float avail = ImGui::GetContentRegionAvail().x;
    thumb_w_ = std::floor((avail - 3 * ImGui::GetStyle().ItemSpacing.x) / 4);
    const float line = ImGui::GetTextLineHeightWithSpacing(), frame = ImGui::GetFrameHeightWithSpacing();
    const float below = 7 * line + 2 * frame + 0.8f * thumb_w_;
    const float max_h = std::max(ImGui::GetContentRegionAvail().y - below, 60.0f);
    const float w = std::floor(std::min(avail, max_h * static_cast<float>(ey / ex)));
    const float h = std::floor(w * static_cast<float>(ex / ey));
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##grid", ImVec2(std::max(w, 1.0f), std::max(h, 1.0f)));
    RecordWidget(s, "push.grid");
    s.push_image = ImageOnScreen{p0.x, p0.y, w, h, g.min_xy_m, g.max_xy_m};
    s.hovered_cell.reset();
    const ImVec2 m = ImGui::GetIO().MousePos;
    int ix = 0, iy = 0;
    const bool on_cell = s.push_image.Inside(m.x, m.y) && s.grid.CellOf(s.push_image.ToWorld(m.x, m.y), &ix, &iy);
    if (ImGui::IsItemHovered() && on_cell) s.hovered_cell = Eigen::Vector2i(ix, iy);
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left) && on_cell) s.ClickCell(ix, iy);
    if (!s.objects_texture.empty()) {
      ImGui::GetWindowDrawList()->AddImage(s.objects_texture.imgui_id(), p0, ImVec2(p0.x + w, p0.y + h));
    }
    DrawGridOverlay(s, s.push_image, true);
    if (s.hovered_cell) {
      ImGui::BeginTooltip();
      ImGui::Text("cell (%d, %d): x %.3f, y %.3f m", ix, iy, s.grid.CellCentre(ix, iy).x(),
                  s.grid.CellCentre(ix, iy).y());
      ImGui::EndTooltip();
    }
  }

  void DrawOutcome(const StudioState& s, const PushOutcome& o) {
    auto flag = [&](const char* name, const PushFlag& f) {
      ImGui::PushStyleColor(ImGuiCol_Text, ToImVec4(s.config.Colour(f.ok ? "valid" : "invalid")));
      ImGui::Text("%s %s", name, f.ok ? "yes" : "no ");
      ImGui::PopStyleColor();
      ImGui::SameLine();
      ImGui::TextWrapped("%s", f.reason.c_str());
    };
    ImGui::Text("last push (%d,%d)->(%d,%d): %s", o.cells.sx, o.cells.sy, o.cells.ex, o.cells.ey,
                o.valid ? "VALID" : "INVALID");
    flag("Valid_i", o.valid_i);
    flag("Valid_e", o.valid_e);
    flag("Valid_c", o.valid_c);
    // in world proportions: the object image spans the bin interior, the bin image its outside
    auto aspect = [](const perception::GridSpec& grid) {
      return static_cast<float>((grid.max_xy_m.x() - grid.min_xy_m.x()) / (grid.max_xy_m.y() - grid.min_xy_m.y()));
    };
    const float aspects[4] = {aspect(s.observation.object_grid), aspect(s.observation.object_grid),
                              aspect(s.observation.bin_grid), aspect(s.observation.bin_grid)};
    const Texture* t[4] = {&before_objects_, &after_objects_, &before_bin_, &after_bin_};
    const char* labels[4] = {"obj before", "obj after", "bin before", "bin after"};
    for (int k = 0; k < 4; ++k) {
      if (k) ImGui::SameLine();
      ImGui::BeginGroup();
      ImGui::TextUnformatted(labels[k]);
      const ImVec2 size(thumb_w_, std::floor(thumb_w_ * aspects[k]));
      if (!t[k]->empty()) {
        ImGui::Image(t[k]->imgui_id(), size);
      } else {
        ImGui::Dummy(size);
      }
      ImGui::EndGroup();
    }
  }

  // the last push's images, uploaded when it changed
  void UploadImages(const StudioState& s) {
    if (s.push_version == uploaded_version_) return;
    uploaded_version_ = s.push_version;
    if (!s.last_push) return;
    before_objects_.Upload(s.last_push->objects_before);
    after_objects_.Upload(s.last_push->objects_after);
    before_bin_.Upload(s.last_push->bin_before);
    after_bin_.Upload(s.last_push->bin_after);
  }

  Texture before_objects_, after_objects_, before_bin_, after_bin_;
  long uploaded_version_ = -1;
  float thumb_w_ = 0.0f;
};

}  // namespace

std::unique_ptr<Panel> MakePushPanel() { return std::make_unique<PushPanel>(); }

}  // namespace pushtamp::ui
