// the scene panel: load, save, reset, generate; what the scene is and what is selected
#include <algorithm>
#include <cstdio>
#include <memory>

#include "engine/sim/dropped_scene.h"
#include "ui/keys.h"
#include "ui/panel.h"

namespace pushtamp::ui {

namespace {

class ScenePanel : public Panel {
 public:
  const char* title() const override { return "Scene"; }
  const char* slot() const override { return "scene"; }

  // ctrl+s saves (in text fields too), r resets
  void HandleKeys(StudioState& s, JobQueue&) override {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.KeyCtrl && ImGui::IsKeyPressed(keys::kS, false)) s.SaveScene(s.scene_path);
    if (io.WantTextInput || io.KeyCtrl) return;
    if (ImGui::IsKeyPressed(keys::kR, false)) s.ResetScene();
  }

  void Draw(StudioState& s, JobQueue& jobs) override {
    // the field follows the state's path unless the user is typing in it
    if (s.scene_path != shown_path_) {
      shown_path_ = s.scene_path;
      std::snprintf(path_buffer_, sizeof(path_buffer_), "%s", shown_path_.c_str());
    }
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputText("##path", path_buffer_, sizeof(path_buffer_))) s.scene_path = shown_path_ = path_buffer_;
    RecordWidget(s, "scene.path");
    if (ImGui::Button("Load")) s.LoadScene(path_buffer_);
    RecordWidget(s, "scene.load");
    ImGui::SameLine();
    if (ImGui::Button("Save")) s.SaveScene(path_buffer_);
    RecordWidget(s, "scene.save");
    ImGui::SameLine();
    if (ImGui::Button("Reset")) s.ResetScene();
    RecordWidget(s, "scene.reset");
    ImGui::Separator();
    const char* generators[] = {"uniform", "interlock", "cluster", "dropped", "authors"};
    int current = 0;
    for (int k = 1; k < 5; ++k) {
      if (s.generator == generators[k]) current = k;
    }
    ImGui::SetNextItemWidth(110);
    if (ImGui::Combo("generator", &current, generators, 5)) s.generator = generators[current];
    RecordWidget(s, "scene.generator");
    ImGui::SetNextItemWidth(110);
    ImGui::InputInt("blocks", &s.generator_blocks);
    s.generator_blocks = std::clamp(s.generator_blocks, 1, 16);
    RecordWidget(s, "scene.blocks");
    ImGui::SetNextItemWidth(110);
    ImGui::InputInt("seed", &s.generator_seed);
    s.generator_seed = std::max(s.generator_seed, 0);
    RecordWidget(s, "scene.seed");
    const bool making = jobs.busy("scene.generate");
    ImGui::BeginDisabled(making);
    if (ImGui::Button(making ? "Settling..." : "Generate")) Generate(s, jobs);
    ImGui::EndDisabled();
    RecordWidget(s, "scene.generate", !making);
    ImGui::Separator();
    ImGui::Text("%d blocks, %s seed %llu", static_cast<int>(s.scene.blocks.size()),
                s.scene.provenance.generator.empty() ? "hand-made" : s.scene.provenance.generator.c_str(),
                s.scene.provenance.seed);
    ImGui::Text("pushes: %d", static_cast<int>(s.history.size()));
    if (s.selected.empty()) {
      ImGui::TextDisabled("click a block in the 3D view");
    } else {
      ImGui::Text("selected: %s", s.selected.c_str());
    }
  }

  // a dropped or authors' scene settles in bullet (up to a second or two for 8 cubes): a job, so frames go
  // on; the other generators take microseconds
  static void Generate(StudioState& s, JobQueue& jobs) {
    if (s.generator != "dropped" && s.generator != "authors") {
      s.GenerateScene(s.generator, s.generator_blocks, s.generator_seed);
      return;
    }
    const std::string gen = s.generator;
    const int n = s.generator_blocks, seed = s.generator_seed;
    jobs.Submit("scene.generate", [gen, n, seed](const CancelFlag&) -> JobQueue::Apply {
      try {
        auto made = std::make_shared<const scene::Scene>(
            sim::GenerateScene(gen, n, static_cast<std::uint64_t>(seed), scene::DefaultGeneratorConfig()));
        return [made, gen, n, seed](StudioState& st) { st.AdoptGeneratedScene(*made, gen, n, seed); };
      } catch (const std::exception& e) {
        const std::string what = e.what();
        return [what](StudioState& st) { st.log.Error("generate failed: " + what); };
      }
    });
  }

 private:
  char path_buffer_[512] = {0};
  std::string shown_path_ = "\x01";  // never a real path: the first frame copies the state's
};

}  // namespace

std::unique_ptr<Panel> MakeScenePanel() { return std::make_unique<ScenePanel>(); }

}  // namespace pushtamp::ui
