#pragma once

// one panel of the studio: it draws its own window's contents over the shared state and queues
// background work on the job queue. the studio lays the panels out (assets/config/studio.json,
// `layout`): one window per layout slot; several panels in one slot share it as tabs.
// to add a panel: docs/studio.md, "Adding a panel".
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <imgui.h>

#include "ui/jobs.h"
#include "ui/studio_state.h"

namespace pushtamp::ui {

class Panel {
 public:
  virtual ~Panel() = default;
  // the window title (and tab label)
  virtual const char* title() const = 0;
  // the layout slot in studio.json: "scene", "plan", "viewport", "log", "observation", "push"
  virtual const char* slot() const = 0;
  // window flags beyond the fixed layout's (no move, resize, collapse)
  virtual ImGuiWindowFlags flags() const { return 0; }
  // keyboard shortcuts, once a frame before any panel draws (check io.WantTextInput: a text
  // field may have the keyboard)
  virtual void HandleKeys(StudioState&, JobQueue&) {}
  // the window's contents, between Begin and End
  virtual void Draw(StudioState& state, JobQueue& jobs) = 0;
};

// records the last imgui item under `name` for scripts ("push.execute")
void RecordWidget(StudioState& state, const std::string& name, bool enabled = true);
ImU32 ToImColour(const Eigen::Vector4f& c);
ImVec4 ToImVec4(const Eigen::Vector4f& c);
// text in the config's valid / invalid colour
void StatusText(const StudioState& state, bool ok, const std::string& text);

// the solver's optimistic plan, stream plan and bindings while it works (plan and hybrid panels)
void DrawLiveSolver(StudioState& state, const LiveSolver& live);

// the panels that come with the studio, in drawing order (ui/panels/*.cpp)
std::unique_ptr<Panel> MakeScenePanel();
std::unique_ptr<Panel> MakePlanPanel();
std::unique_ptr<Panel> MakeViewportPanel();
std::unique_ptr<Panel> MakeLogPanel();
std::unique_ptr<Panel> MakeObservationPanel();
std::unique_ptr<Panel> MakePushPanel();
std::unique_ptr<Panel> MakeMonitorPanel();
// with engine/pusher and engine/hybrid built in (PUSHTAMP_UI_HAVE_PUSHER)
std::unique_ptr<Panel> MakePusherPanel();
std::unique_ptr<Panel> MakeHybridPanel();
std::unique_ptr<Panel> MakeTeleopPanel();
std::vector<std::unique_ptr<Panel>> DefaultPanels();

}  // namespace pushtamp::ui
