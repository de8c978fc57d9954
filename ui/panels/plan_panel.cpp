// the plan panel: solve with the tamp solver (stepped, cancellable), list the plan's actions,
// play and step through its trajectory (the 3d view shows it)
#include <algorithm>
#include <string>

#include "ui/keys.h"
#include "ui/panel.h"

namespace pushtamp::ui {

namespace {

class PlanPanel : public Panel {
 public:
  const char* title() const override { return "Plan"; }
  const char* slot() const override { return "plan"; }

  // space plays or pauses, left / right step
  void HandleKeys(StudioState& s, JobQueue&) override {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput || io.KeyCtrl) return;
    if (ImGui::IsKeyPressed(keys::kSpace, false)) s.TogglePlay();
    if (ImGui::IsKeyPressed(keys::kRight, true)) s.StepPlan(+1);
    if (ImGui::IsKeyPressed(keys::kLeft, true)) s.StepPlan(-1);
  }

  void Draw(StudioState& s, JobQueue&) override {
    const bool available = s.plan_backend->available();
    StatusText(s, available, s.plan_backend->status());
    if (s.solving) {
      if (ImGui::Button("Cancel")) s.CancelSolve();
      RecordWidget(s, "plan.cancel");
      ImGui::SameLine();
      ImGui::Text("solving %.1f s", WallClockS() - s.solve_started_s);
      ImGui::TextWrapped("%s", s.plan_backend->Progress().c_str());
    } else {
      ImGui::BeginDisabled(!available);
      if (ImGui::Button("Solve")) s.SolvePlan();
      ImGui::EndDisabled();
      RecordWidget(s, "plan.solve", available);
    }
    PlanView& v = s.plan;
    const int total = v.total_steps();
    const bool has_trajectory = total > 0;
    ImGui::SameLine();
    ImGui::BeginDisabled(!has_trajectory);
    if (ImGui::Button(v.playing ? "Pause" : "Play")) s.TogglePlay();
    RecordWidget(s, "plan.play", has_trajectory);
    ImGui::SameLine();
    if (ImGui::Button("<")) s.StepPlan(-1);
    RecordWidget(s, "plan.prev", has_trajectory);
    ImGui::SameLine();
    if (ImGui::Button(">")) s.StepPlan(+1);
    RecordWidget(s, "plan.step", has_trajectory);
    int step = v.step;
    ImGui::SetNextItemWidth(-1);
    if (ImGui::SliderInt("##step", &step, 0, std::max(total - 1, 0), "step %d")) s.StepPlan(step - v.step);
    RecordWidget(s, "plan.slider", has_trajectory);
    ImGui::EndDisabled();
    ImGui::Separator();
    if (v.plan.actions.empty()) {
      ImGui::TextDisabled(s.solving ? "solving..." : available ? "no plan: press Solve" : "no plan: the solver is not available");
    }
    ImGui::BeginChild("##actions");
    for (int i = 0; i < static_cast<int>(v.plan.actions.size()); ++i) {
      const PlanAction& a = v.plan.actions[i];
      std::string label = std::to_string(i + 1) + ". " + a.name + "(";
      for (size_t k = 0; k < a.arguments.size(); ++k) label += (k ? ", " : "") + a.arguments[k];
      label += ")##" + std::to_string(i);
      if (ImGui::Selectable(label.c_str(), v.action == i)) {
        v.action = i;
        // jump to the action's first trajectory step
        int first = 0;
        for (int k = 0; k < i; ++k) first += static_cast<int>(v.plan.actions[k].trajectory.size());
        if (total > 0) v.step = std::min(first, total - 1);
      }
      RecordWidget(s, "plan.action." + std::to_string(i));
    }
    ImGui::EndChild();
  }
};

}  // namespace

std::unique_ptr<Panel> MakePlanPanel() { return std::make_unique<PlanPanel>(); }

}  // namespace pushtamp::ui
