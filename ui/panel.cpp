#include "ui/panel.h"

namespace pushtamp::ui {

void RecordWidget(StudioState& state, const std::string& name, bool enabled) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  state.widgets.Record(name, WidgetRect{a.x, a.y, b.x, b.y, enabled});
}

ImU32 ToImColour(const Eigen::Vector4f& c) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c.x(), c.y(), c.z(), c.w())); }
ImVec4 ToImVec4(const Eigen::Vector4f& c) { return ImVec4(c.x(), c.y(), c.z(), c.w()); }

void StatusText(const StudioState& state, bool ok, const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ToImVec4(state.config.Colour(ok ? "valid" : "invalid")));
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}

std::vector<std::unique_ptr<Panel>> DefaultPanels() {
  std::vector<std::unique_ptr<Panel>> panels;
  panels.push_back(MakeScenePanel());
  panels.push_back(MakePlanPanel());
  panels.push_back(MakeViewportPanel());
  panels.push_back(MakeLogPanel());
  panels.push_back(MakeObservationPanel());
  panels.push_back(MakePushPanel());
  panels.push_back(MakeMonitorPanel());
#ifdef PUSHTAMP_UI_HAVE_PUSHER
  panels.push_back(MakePusherPanel());
  panels.push_back(MakeHybridPanel());
#endif
  panels.push_back(MakeTeleopPanel());
  return panels;
}

}  // namespace pushtamp::ui
