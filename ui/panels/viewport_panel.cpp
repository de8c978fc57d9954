// the 3d view: the scene and the robot rendered into a texture (only when something shown
// changed); orbit, pan, zoom; click picks a body, shift+click a push-grid cell
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "engine/render/gl.h"
#include "engine/render/scene_draw.h"
#include "ui/gl_texture.h"
#include "ui/panel.h"

namespace pushtamp::ui {

namespace {

render::ScenePalette PaletteFrom(const StudioConfig& c) {
  render::ScenePalette p;
  p.floor = c.Colour("floor");
  p.wall = c.Colour("wall");
  p.block = c.Colour("block");
  p.plate = c.Colour("plate");
  return p;
}

// a thin box from a to b (world), of the given width and height
render::DrawItem Segment(int mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width_m,
                         double height_m, const Eigen::Vector4f& rgba) {
  render::DrawItem item;
  item.mesh = mesh;
  const Eigen::Vector3d d = b - a;
  const double yaw = std::atan2(d.y(), d.x());
  item.X_WM.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  item.X_WM.translation() = 0.5 * (a + b);
  item.scale_M = Eigen::Vector3f(static_cast<float>(std::max(d.head<2>().norm(), 1e-4)), static_cast<float>(width_m),
                                 static_cast<float>(height_m));
  item.rgba = rgba;
  return item;
}

class ViewportPanel : public Panel {
 public:
  const char* title() const override { return "3D view"; }
  const char* slot() const override { return "viewport"; }
  ImGuiWindowFlags flags() const override { return ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse; }

  void Draw(StudioState& s, JobQueue&) override {
    ImGui::Checkbox("grid in 3D", &grid_in_3d_);
    RecordWidget(s, "viewport.grid");
    ImGui::SameLine();
    if (ImGui::Button("Home")) s.view_camera = OrbitCamera::FromDefaults(s.config.view);
    RecordWidget(s, "viewport.home");
    ImGui::SameLine();
    ImGui::TextDisabled("(?)");
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip("left drag: orbit\nright or middle drag: pan\nwheel: zoom\nclick: select a block\n"
                        "shift+click: push start / end cell");
    }
    const float line = ImGui::GetTextLineHeightWithSpacing();
    ImVec2 size = ImGui::GetContentRegionAvail();
    size.y -= line;
    size.x = std::max(size.x, 16.0f);
    size.y = std::max(size.y, 16.0f);
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##view", size,
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                               ImGuiButtonFlags_MouseButtonMiddle);
    RecordWidget(s, "viewport.image");
    HandleMouse(s, p0, size);
    RenderView(s, static_cast<int>(size.x), static_cast<int>(size.y));
    // gl textures run bottom-up
    ImGui::GetWindowDrawList()->AddImage(target_->imgui_id(), p0, ImVec2(p0.x + size.x, p0.y + size.y), ImVec2(0, 1),
                                         ImVec2(1, 0));
    DrawReplayLabel(s, p0);
    if (const scene::Box* box = s.FindBody(s.selected)) {
      ImGui::Text("%s: %s", box->name.c_str(), FormatPose(*box).c_str());
    } else {
      ImGui::TextDisabled("nothing selected");
    }
  }

 private:
  // which run plays, in the view's corner: "executed (physics)  t 12.40 s  pick block_1 grasp" or
  // "planned  step 40 / 212"
  static void DrawReplayLabel(StudioState& s, const ImVec2& p0) {
    const PlanView& v = s.plan;
    s.view_replay_label.clear();
    if (v.plan.actions.empty() || v.total_steps() == 0) return;
    char text[200];
    if (v.replaying_executed()) {
      const ExecutedRun& run = *v.executed;
      const int k = std::clamp(v.step, 0, static_cast<int>(run.frames.size()) - 1);
      const char* when = run.failure_frame < 0 || k < run.failure_frame ? ""
                         : k == run.failure_frame                       ? "  (the failure)"
                                                                        : "  (after the failure)";
      std::snprintf(text, sizeof text, "executed (physics)  t %.2f s  %s%s", run.frames[k].t_s, run.PhaseOf(k).c_str(),
                    when);
    } else {
      std::snprintf(text, sizeof text, "planned  step %d / %d", v.step + 1, v.total_steps());
    }
    ImGui::GetWindowDrawList()->AddText(ImVec2(p0.x + 6, p0.y + 4), ImGui::GetColorU32(ImGuiCol_Text), text);
    s.view_replay_label = text;
  }

  void HandleMouse(StudioState& s, const ImVec2& p0, const ImVec2& size) {
    const ImGuiIO& io = ImGui::GetIO();
    OrbitCamera& orbit = s.view_camera;
    const double rad_per_px = s.config.view.orbit_deg_per_px * 3.14159265358979 / 180.0;
    if (ImGui::IsItemActive()) {
      if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f)) orbit.Orbit(io.MouseDelta.x, io.MouseDelta.y, rad_per_px);
      if (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 2.0f) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 2.0f)) {
        orbit.Pan(io.MouseDelta.x, io.MouseDelta.y, s.config.view.pan_m_per_px);
      }
    }
    if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) orbit.Zoom(std::pow(s.config.view.zoom_per_wheel, io.MouseWheel));
    // a click without a drag picks what is under the mouse
    if (!ImGui::IsItemDeactivated() || !ImGui::IsMouseReleased(ImGuiMouseButton_Left)) return;
    const ImVec2 d(io.MousePos.x - io.MouseClickedPos[0].x, io.MousePos.y - io.MouseClickedPos[0].y);
    if (d.x * d.x + d.y * d.y >= 9.0f || last_camera_.width_px != static_cast<int>(size.x)) return;
    Eigen::Vector3d origin, direction;
    last_camera_.PixelRay(io.MousePos.x - p0.x - 0.5, io.MousePos.y - p0.y - 0.5, &origin, &direction);
    if (io.KeyShift) {
      // shift+click: the push-grid cell where the ray meets the floor
      if (direction.z() < -1e-9) {
        const Eigen::Vector3d p = origin - (origin.z() / direction.z()) * direction;
        int cx = 0, cy = 0;
        if (s.grid.CellOf(p.head<2>(), &cx, &cy)) {
          s.ClickCell(cx, cy);
        } else {
          s.log.Warning("shift+click: no push-grid cell there");
        }
      }
    } else {
      const auto hit = PickBox(s.scene, origin, direction);
      s.Select(hit ? hit->body : "");
    }
  }

  std::vector<render::DrawItem> OverlayItems(const StudioState& s) const {
    std::vector<render::DrawItem> items;
    const PushGrid& grid = s.grid;
    const int box = s.renderer->unit_box();
    const double z = 0.0015;
    if (grid_in_3d_) {
      const Eigen::Vector4f c = s.config.Colour("grid");
      const Eigen::Vector2d lo = grid.origin_xy_m, hi = grid.MaxCorner();
      for (int i = 0; i <= grid.nx; ++i) {
        const double x = lo.x() + i * grid.cell_m.x();
        items.push_back(Segment(box, {x, lo.y(), z}, {x, hi.y(), z}, 0.0012, 0.001, c));
      }
      for (int j = 0; j <= grid.ny; ++j) {
        const double y = lo.y() + j * grid.cell_m.y();
        items.push_back(Segment(box, {lo.x(), y, z}, {hi.x(), y, z}, 0.0012, 0.001, c));
      }
    }
    auto tile = [&](const Eigen::Vector2i& cell, const Eigen::Vector4f& c) {
      render::DrawItem t;
      t.mesh = box;
      const Eigen::Vector2d p = grid.CellCentre(cell.x(), cell.y());
      t.X_WM.translation() = Eigen::Vector3d(p.x(), p.y(), z + 0.001);
      t.scale_M = Eigen::Vector3f(static_cast<float>(grid.cell_m.x()), static_cast<float>(grid.cell_m.y()), 0.002f);
      t.rgba = c;
      items.push_back(t);
    };
    if (s.push_start) tile(*s.push_start, s.config.Colour("start_cell"));
    if (s.push_end) tile(*s.push_end, s.config.Colour("end_cell"));
    if (s.push_start && s.push_end && *s.push_start != *s.push_end) {
      // the arrow floats above the blocks so it is never hidden
      const Eigen::Vector4f c = s.config.Colour("arrow");
      const double h = grid.push_height_m + 0.04;
      const Eigen::Vector2d a2 = grid.CellCentre(s.push_start->x(), s.push_start->y());
      const Eigen::Vector2d b2 = grid.CellCentre(s.push_end->x(), s.push_end->y());
      const Eigen::Vector3d a(a2.x(), a2.y(), h), b(b2.x(), b2.y(), h);
      const Eigen::Vector3d d = (b - a).normalized();
      const Eigen::Vector3d side(-d.y(), d.x(), 0.0);
      const double head = std::min(0.025, 0.5 * (b - a).norm());
      items.push_back(Segment(box, a, b - 0.5 * head * d, 0.006, 0.006, c));
      items.push_back(Segment(box, b, b - head * d + 0.6 * head * side, 0.006, 0.006, c));
      items.push_back(Segment(box, b, b - head * d - 0.6 * head * side, 0.006, 0.006, c));
    }
    // the selected plan action's grasp and placed pose as small axis triads
    const PlanView& v = s.plan;
    if (v.action >= 0 && v.action < static_cast<int>(v.plan.actions.size())) {
      const PlanAction& act = v.plan.actions[v.action];
      auto triad = [&](const Eigen::Isometry3d& X) {
        const Eigen::Vector4f rgb[3] = {{0.9f, 0.2f, 0.2f, 1}, {0.2f, 0.9f, 0.2f, 1}, {0.2f, 0.3f, 0.95f, 1}};
        for (int k = 0; k < 3; ++k) {
          render::DrawItem t;
          t.mesh = box;
          const Eigen::Vector3d axis = X.linear().col(k);
          t.X_WM = X;
          t.X_WM.translation() = X.translation() + 0.03 * axis;
          Eigen::Vector3f sc(0.006f, 0.006f, 0.006f);
          sc[k] = 0.06f;
          t.scale_M = sc;
          t.rgba = rgb[k];
          items.push_back(t);
        }
      };
      if (act.has_grasp) triad(act.X_WG);
      if (act.has_pose) triad(act.X_WO);
    }
    return items;
  }

  // everything the 3d view depends on; the view is re-rendered only when this changes
  std::vector<double> Signature(const StudioState& s, int width_px, int height_px) const {
    const OrbitCamera& o = s.view_camera;
    std::vector<double> v = {static_cast<double>(width_px), static_cast<double>(height_px), o.target_m.x(),
                             o.target_m.y(), o.target_m.z(), o.yaw_rad, o.pitch_rad, o.distance_m, o.fov_y_rad,
                             static_cast<double>(s.scene_version), static_cast<double>(s.plan.plan.actions.size()),
                             static_cast<double>(s.plan.step), static_cast<double>(s.plan.action),
                             s.plan.replaying_executed() ? 1.0 : 0.0, grid_in_3d_ ? 1.0 : 0.0};
    for (const auto& c : {s.push_start, s.push_end}) {
      v.push_back(c ? c->x() : -1.0);
      v.push_back(c ? c->y() : -1.0);
    }
    for (char ch : s.selected) v.push_back(ch);
    return v;
  }

  void RenderView(StudioState& s, int width_px, int height_px) {
    if (!target_ || target_->width_px() != width_px || target_->height_px() != height_px) {
      target_.reset();
      target_ = std::make_unique<ColorTarget>(width_px, height_px);
      last_signature_.clear();
    }
    // the texture keeps the last render while nothing it shows changed
    std::vector<double> signature = Signature(s, width_px, height_px);
    if (signature == last_signature_) return;
    last_signature_ = std::move(signature);
    ++s.view_renders;
    render::SceneDrawOptions options;
    options.robot = &s.robot.tree;
    options.robot_q = s.DisplayedRobotPositions();
    render::SceneDrawList list =
        render::BuildSceneDrawList(*s.renderer, s.DisplayedScene(), options, PaletteFrom(s.config));
    if (!s.selected.empty()) {
      const std::uint32_t id = list.IdOf(s.selected);
      for (auto& item : list.items) {
        if (id != render::kNoBody && item.body_id == id) item.rgba = s.config.Colour("selected");
      }
    }
    for (auto& item : OverlayItems(s)) list.items.push_back(item);
    last_camera_ = s.view_camera.ToCamera(width_px, height_px);
    // keep imgui's framebuffer binding: the headless driver draws the ui into its own fbo
    GLint previous_fbo = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous_fbo);
    GLint previous_viewport[4];
    glGetIntegerv(GL_VIEWPORT, previous_viewport);
    target_->BindAndClear(s.config.Colour("background"));
    glEnable(GL_DEPTH_TEST);
    s.renderer->Draw(list.items, last_camera_);
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous_fbo));
    glViewport(previous_viewport[0], previous_viewport[1], previous_viewport[2], previous_viewport[3]);
  }

  bool grid_in_3d_ = true;
  std::unique_ptr<ColorTarget> target_;
  std::vector<double> last_signature_;
  render::Camera last_camera_;
};

}  // namespace

std::unique_ptr<Panel> MakeViewportPanel() { return std::make_unique<ViewportPanel>(); }

}  // namespace pushtamp::ui
