#include "ui/studio.h"

#include <cmath>
#include <map>

#include <imgui.h>

#include "engine/common/error.h"
#include "engine/render/gl.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/dropped_scene.h"
#include "engine/scene/scene_json.h"

namespace pushtamp::ui {

Studio::Studio(StudioConfig config, const std::string& scene_path, const PushBackendFactory& push,
               const PlanBackendFactory& plan)
    : state_(std::make_unique<StudioState>(std::move(config), push, plan)), panels_(DefaultPanels()) {
  StudioState& s = *state_;
  s.jobs = &jobs_;
  s.log.Info("gl: " + std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))));
  s.log.Info(s.push_backend->status());
  s.log.Info(s.plan_backend->status());
  if (!scene_path.empty()) {
    // a bad file at start-up is the caller's error: let it throw
    scene::Scene scene = scene::LoadScene(scene_path);
    s.scene_path = scene_path;
    s.SetScene(scene, "loaded " + scene_path, true);
  } else {
    const scene::Scene scene =
        sim::GenerateScene(s.generator, s.generator_blocks, s.generator_seed, scene::DefaultGeneratorConfig());
    s.scene_path = "scene.json";
    s.SetScene(scene, "generated default scene: " + s.generator + ", " + std::to_string(s.generator_blocks) +
                          " blocks, seed " + std::to_string(s.generator_seed),
               true);
  }
}

Studio::~Studio() {
  // background work first (it may still hand results to the state), then the panels' gl
  // objects, then the state's
  jobs_.Shutdown();
  panels_.clear();
  state_.reset();
  // a deleted program stays current until another is used; imgui's backend restores the
  // current program after drawing, so leave none current rather than a dead one
  glUseProgram(0);
}

void Studio::AddPanel(std::unique_ptr<Panel> panel) { panels_.push_back(std::move(panel)); }

bool Studio::ShowPanel(const std::string& title) {
  for (const auto& p : panels_) {
    if (title == p->title()) {
      show_panel_ = title;
      return true;
    }
  }
  return false;
}

std::optional<Eigen::Vector2f> Studio::PushCellOnScreen(int ix, int iy) const {
  if (!state_->push_image.valid() || !state_->grid.Contains(ix, iy)) return std::nullopt;
  return state_->push_image.ToScreen(state_->grid.CellCentre(ix, iy));
}

void Studio::Place(const char* slot) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const PanelRect r = state_->config.Panel(slot);
  ImGui::SetNextWindowPos(ImVec2(std::floor(r.x * display.x), std::floor(r.y * display.y)), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(std::floor(r.w * display.x), std::floor(r.h * display.y)), ImGuiCond_Always);
}

void Studio::Frame(float dt_s) {
  StudioState& s = *state_;
  ImGui::GetIO().FontGlobalScale = s.config.font_scale;
  s.time_s += dt_s;
  s.log.set_time_s(s.time_s);
  s.widgets.Clear();
  // background results and playback land before drawing so the panels show them
  jobs_.ApplyFinished(s);
  s.AdvancePlayback(dt_s);
  for (auto& p : panels_) p->HandleKeys(s, jobs_);
  DrawPanels();
}

void Studio::DrawPanels() {
  StudioState& s = *state_;
  // the slots in the order their first panel comes
  std::vector<std::string> slots;
  std::map<std::string, std::vector<Panel*>> by_slot;
  for (auto& p : panels_) {
    if (!by_slot.count(p->slot())) slots.push_back(p->slot());
    by_slot[p->slot()].push_back(p.get());
  }
  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  for (const std::string& slot : slots) {
    const std::vector<Panel*>& group = by_slot[slot];
    Place(slot.c_str());
    if (group.size() == 1) {
      Panel& p = *group.front();
      ImGui::Begin(p.title(), nullptr, fixed | p.flags());
      p.Draw(s, jobs_);
      ImGui::End();
      continue;
    }
    // several panels in one slot: one window, a tab each
    ImGui::Begin((std::string(group.front()->title()) + "##" + slot).c_str(), nullptr, fixed | group.front()->flags());
    if (ImGui::BeginTabBar(("##tabs." + slot).c_str())) {
      for (Panel* p : group) {
        const bool select = show_panel_ == p->title();
        const bool open = ImGui::BeginTabItem(p->title(), nullptr, select ? ImGuiTabItemFlags_SetSelected : 0);
        RecordWidget(s, std::string("tab.") + p->title());
        if (select) show_panel_.clear();
        if (open) {
          p->Draw(s, jobs_);
          ImGui::EndTabItem();
        }
      }
      ImGui::EndTabBar();
    }
    ImGui::End();
  }
}

}  // namespace pushtamp::ui
