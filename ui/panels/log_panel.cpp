// the log panel: every action and error with the studio time; errors in red
#include "ui/panel.h"

namespace pushtamp::ui {

namespace {

class LogPanel : public Panel {
 public:
  const char* title() const override { return "Log"; }
  const char* slot() const override { return "log"; }

  void Draw(StudioState& s, JobQueue&) override {
    if (ImGui::Button("Clear")) s.log.Clear();
    RecordWidget(s, "log.clear");
    ImGui::SameLine();
    ImGui::TextDisabled("%d errors so far", s.log.num_errors());
    ImGui::BeginChild("##lines", ImVec2(0, 0), true, ImGuiWindowFlags_HorizontalScrollbar);
    for (const auto& line : s.log.lines()) {
      const bool colour = line.level != Log::Level::kInfo;
      if (colour) {
        ImGui::PushStyleColor(ImGuiCol_Text, line.level == Log::Level::kError ? ToImVec4(s.config.Colour("invalid"))
                                                                            : ImVec4(0.95f, 0.75f, 0.25f, 1.0f));
      }
      ImGui::Text("%7.2f %-5s %s", line.time_s, LevelName(line.level), line.text.c_str());
      if (colour) ImGui::PopStyleColor();
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 1.0f) ImGui::SetScrollHereY(1.0f);
    ImGui::EndChild();
  }
};

}  // namespace

std::unique_ptr<Panel> MakeLogPanel() { return std::make_unique<LogPanel>(); }

}  // namespace pushtamp::ui
