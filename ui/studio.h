#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ui/jobs.h"
#include "ui/panel.h"
#include "ui/plan_backend.h"
#include "ui/push_backend.h"
#include "ui/studio_config.h"
#include "ui/studio_state.h"

namespace pushtamp::ui {

// the workstation: the shared state (ui/studio_state.h), the job queue for background work
// (ui/jobs.h) and the panels (ui/panel.h, ui/panels/*.cpp) over them. one Studio lives in one gl
// context (a glfw window or the headless egl context) and draws with imgui between NewFrame and
// Render; it never creates the context. actions that fail log an error (never throw out of Frame).
class Studio {
 public:
  // loads the robot, makes the renderer and the observer (needs a current gl 3.3 context) and
  // opens the default scene (config generator) unless a scene path is given; a bad scene path
  // throws pushtamp::Error naming the file
  Studio(StudioConfig config, const std::string& scene_path = "", const PushBackendFactory& push = MakePushBackend,
         const PlanBackendFactory& plan = MakePlanBackend);
  ~Studio();
  Studio(const Studio&) = delete;
  Studio& operator=(const Studio&) = delete;

  // one ui frame: finished background work applied, keyboard shortcuts, every panel.
  // call between ImGui::NewFrame() and ImGui::Render(); dt_s advances playback
  void Frame(float dt_s);

  // the panels, in drawing order; a panel whose slot another panel already has becomes a tab of
  // that window (docs/studio.md, "Adding a panel")
  void AddPanel(std::unique_ptr<Panel> panel);
  const std::vector<std::unique_ptr<Panel>>& panels() const { return panels_; }
  // brings a panel's tab to the front in the next frame (by title); false if there is none
  bool ShowPanel(const std::string& title);

  StudioState& state() { return *state_; }
  const StudioState& state() const { return *state_; }
  JobQueue& jobs() { return jobs_; }

  // actions (the state's, kept here for scripts and tests)
  bool LoadScene(const std::string& path) { return state_->LoadScene(path); }
  bool SaveScene(const std::string& path) { return state_->SaveScene(path); }
  bool GenerateScene(const std::string& generator, int num_blocks, int seed) {
    return state_->GenerateScene(generator, num_blocks, seed);
  }
  void ResetScene() { state_->ResetScene(); }
  void ClickCell(int ix, int iy) { state_->ClickCell(ix, iy); }
  void ClearCells() { state_->ClearCells(); }
  bool ExecutePush() { return state_->ExecutePush(); }
  bool UndoPush() { return state_->UndoPush(); }
  void Select(const std::string& body) { state_->Select(body); }
  bool SolvePlan() { return state_->SolvePlan(); }
  void CancelSolve() { state_->CancelSolve(); }
  bool solving() const { return state_->solving; }
  void StepPlan(int delta) { state_->StepPlan(delta); }
  void TogglePlay() { state_->TogglePlay(); }

  // state, for scripts and tests
  const StudioConfig& config() const { return state_->config; }
  const scene::Scene& scene() const { return state_->scene; }
  const std::string& scene_path() const { return state_->scene_path; }
  void set_scene_path(const std::string& path) { state_->scene_path = path; }
  const std::string& selected() const { return state_->selected; }
  std::optional<PushCells> push_cells() const { return state_->push_cells(); }
  const std::optional<Eigen::Vector2i>& push_start() const { return state_->push_start; }
  const std::optional<Eigen::Vector2i>& push_end() const { return state_->push_end; }
  const std::optional<PushOutcome>& last_push() const { return state_->last_push; }
  int num_pushes() const { return static_cast<int>(state_->history.size()); }
  const PushBackend& push_backend() const { return *state_->push_backend; }
  const PlanBackend& plan_backend() const { return *state_->plan_backend; }
  const Plan& plan() const { return state_->plan.plan; }
  const Eigen::VectorXd& robot_q() const { return state_->robot_q; }
  Eigen::VectorXd DisplayedRobotPositions() const { return state_->DisplayedRobotPositions(); }
  scene::Scene DisplayedScene() const { return state_->DisplayedScene(); }
  int plan_action() const { return state_->plan.action; }
  int plan_step() const { return state_->plan.step; }
  bool playing() const { return state_->plan.playing; }
  const perception::Observation& observation() const { return state_->observation; }
  Log& log() { return state_->log; }
  const Log& log() const { return state_->log; }
  const WidgetRegistry& widgets() const { return state_->widgets; }
  OrbitCamera& view_camera() { return state_->view_camera; }
  int view_renders() const { return state_->view_renders; }
  const PushGrid& push_grid() const { return state_->grid; }
  const std::optional<HoveredPixel>& hovered_pixel() const { return state_->hovered_pixel; }
  const std::optional<Eigen::Vector2i>& hovered_cell() const { return state_->hovered_cell; }
  // where a push-grid cell's centre was drawn in the push panel last frame, if it was
  std::optional<Eigen::Vector2f> PushCellOnScreen(int ix, int iy) const;

 private:
  void DrawPanels();
  void Place(const char* slot);

  std::unique_ptr<StudioState> state_;
  std::vector<std::unique_ptr<Panel>> panels_;
  std::string show_panel_;  // a tab to select in the next frame
  JobQueue jobs_;  // shut down first in the destructor
};

}  // namespace pushtamp::ui
