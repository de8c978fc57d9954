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
      live_ = s.plan_live->Get();
      ImGui::TextWrapped("%s", live_.progress.c_str());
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
    if (ImGui::SliderInt("##step", &step, 0, std::max(total - 1, 0), v.replaying_executed() ? "frame %d" : "step %d")) {
      s.StepPlan(step - v.step);
    }
    RecordWidget(s, "plan.slider", has_trajectory);
    ImGui::EndDisabled();
    DrawReplay(s);
    ImGui::Separator();
    if (v.plan.actions.empty()) {
      ImGui::TextDisabled(s.solving ? "solving..." : available ? "no plan: press Solve" : "no plan: the solver is not available");
    }
    if (s.solving) DrawLiveSolver(s, live_);
    ImGui::BeginChild("##actions");
    for (int i = 0; i < static_cast<int>(v.plan.actions.size()); ++i) {
      const PlanAction& a = v.plan.actions[i];
      std::string label = std::to_string(i + 1) + ". " + a.name + "(";
      for (size_t k = 0; k < a.arguments.size(); ++k) label += (k ? ", " : "") + a.arguments[k];
      label += ")##" + std::to_string(i);
      if (ImGui::Selectable(label.c_str(), v.action == i)) {
        v.action = i;
        // jump to the action's first trajectory step, or its first executed frame
        int first = 0;
        if (v.replaying_executed()) {
          const auto& frames = v.executed->frames;
          while (first + 1 < static_cast<int>(frames.size()) && frames[first].action < i) ++first;
        } else {
          for (int k = 0; k < i; ++k) first += static_cast<int>(v.plan.actions[k].trajectory.size());
        }
        if (total > 0) v.step = std::min(first, total - 1);
      }
      RecordWidget(s, "plan.action." + std::to_string(i));
    }
    ImGui::EndChild();
  }

 private:
  // what the 3d view plays: the executed physics or the planned trajectory (a choice once the
  // plan was executed), the time and phase of the frame shown, the failure and a jump to it
  static void DrawReplay(StudioState& s) {
    PlanView& v = s.plan;
    if (v.plan.actions.empty()) return;
    if (v.executed && !v.executed->frames.empty()) {
      int planned = v.planned ? 1 : 0;
      if (ImGui::RadioButton("executed (physics)", &planned, 0)) s.ShowPlanned(false);
      RecordWidget(s, "plan.replay.executed");
      ImGui::SameLine();
      if (ImGui::RadioButton("planned", &planned, 1)) s.ShowPlanned(true);
      RecordWidget(s, "plan.replay.planned");
    }
    if (v.replaying_executed()) {
      const ExecutedRun& run = *v.executed;
      const int k = std::clamp(v.step, 0, static_cast<int>(run.frames.size()) - 1);
      ImGui::TextWrapped("playing: executed (physics)  t %.2f / %.2f s  %s", run.frames[k].t_s, run.frames.back().t_s,
                  run.PhaseOf(k).c_str());
      if (!run.failure.empty()) {
        StatusText(s, false, "failed: " + run.failure);
        if (ImGui::SmallButton("show failure##plan")) s.JumpToFailure();
        RecordWidget(s, "plan.failure", run.failure_frame >= 0);
      }
    } else {
      ImGui::TextWrapped("playing: planned%s", v.executed ? " (not what physics did)" : "");
    }
    RecordWidget(s, "plan.replay");
  }

  LiveSolver live_;
};

}  // namespace

void DrawLiveSolver(StudioState& s, const LiveSolver& live) {
  auto list = [&](const char* label, const std::vector<std::string>& lines, const char* widget) {
    ImGui::Text("%s (%d)", label, static_cast<int>(lines.size()));
    RecordWidget(s, widget, !lines.empty());
    ImGui::Indent();
    for (const auto& line : lines) ImGui::TextWrapped("%s", line.c_str());
    ImGui::Unindent();
  };
  list("optimistic plan", live.optimistic_plan, "live.optimistic_plan");
  list("stream plan", live.stream_plan, "live.stream_plan");
  list("bindings", live.bindings, "live.bindings");
  ImGui::Separator();
}

std::unique_ptr<Panel> MakePlanPanel() { return std::make_unique<PlanPanel>(); }

}  // namespace pushtamp::ui
