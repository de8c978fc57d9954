#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/perception/observer.h"
#include "engine/render/renderer.h"
#include "engine/robot/robot_model.h"
#include "engine/scene/scene.h"
#include "ui/gl_texture.h"
#include "ui/log.h"
#include "ui/orbit_camera.h"
#include "ui/plan_backend.h"
#include "ui/push_backend.h"
#include "ui/studio_config.h"
#include "ui/widget_registry.h"

namespace pushtamp::ui {

// how world (x, y) maps onto an image drawn on screen: row 0 at the largest x, column 0 at
// the largest y (as perception::GridSpec lays images out)
struct ImageOnScreen {
  float x0 = 0, y0 = 0, w = 0, h = 0;  // display pixels
  Eigen::Vector2d min_xy_m = Eigen::Vector2d::Zero(), max_xy_m = Eigen::Vector2d::Ones();
  bool valid() const { return w > 0 && h > 0; }
  Eigen::Vector2f ToScreen(const Eigen::Vector2d& xy_m) const;
  Eigen::Vector2d ToWorld(float sx, float sy) const;
  bool Inside(float sx, float sy) const { return sx >= x0 && sy >= y0 && sx < x0 + w && sy < y0 + h; }
};

// the workstation: its state and every panel. one Studio lives in one gl context (a glfw window
// or the headless egl context) and draws with imgui between NewFrame and Render; it never
// creates the context. actions that fail log an error (never throw out of Frame).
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

  // one ui frame: every panel, keyboard shortcuts, the 3d view rendered into its texture.
  // call between ImGui::NewFrame() and ImGui::Render(); dt_s advances playback
  void Frame(float dt_s);

  // actions: the panels, keyboard and scripts go through these. false (and a log error) on failure
  bool LoadScene(const std::string& path);
  bool SaveScene(const std::string& path);
  bool GenerateScene(const std::string& generator, int num_blocks, int seed);
  void ResetScene();
  void ClickCell(int ix, int iy);  // start, then end, then start again
  void ClearCells();
  bool ExecutePush();
  bool UndoPush();
  void Select(const std::string& body);  // "" clears
  // starts the solver; it runs a slice of steps each frame until it finishes or is cancelled
  bool SolvePlan();
  void CancelSolve();
  bool solving() const { return solving_; }
  void StepPlan(int delta);
  void TogglePlay();

  // state, for panels, scripts and tests
  const StudioConfig& config() const { return config_; }
  const scene::Scene& scene() const { return scene_; }
  const std::string& scene_path() const { return scene_path_; }
  void set_scene_path(const std::string& path);
  const std::string& selected() const { return selected_; }
  std::optional<PushCells> push_cells() const;
  const std::optional<Eigen::Vector2i>& push_start() const { return push_start_; }
  const std::optional<Eigen::Vector2i>& push_end() const { return push_end_; }
  const std::optional<PushOutcome>& last_push() const { return last_push_; }
  int num_pushes() const { return static_cast<int>(history_.size()); }
  const PushBackend& push_backend() const { return *push_backend_; }
  const PlanBackend& plan_backend() const { return *plan_backend_; }
  const Plan& plan() const { return plan_; }
  const Eigen::VectorXd& robot_q() const { return robot_q_; }
  // what the 3d view draws: the plan's trajectory at the current step, else robot_q()
  Eigen::VectorXd DisplayedRobotPositions() const;
  // the scene as the 3d view draws it: with a plan, blocks picked so far ride in the hand or
  // stand where they were placed at the current step
  scene::Scene DisplayedScene() const;
  int plan_action() const { return plan_action_; }
  int plan_step() const { return plan_step_; }
  bool playing() const { return playing_; }
  const perception::Observation& observation() const { return observation_; }
  Log& log() { return log_; }
  const Log& log() const { return log_; }
  const WidgetRegistry& widgets() const { return widgets_; }
  OrbitCamera& view_camera() { return orbit_; }
  // how many times the 3d view was rendered (it is skipped while nothing it shows changed)
  int view_renders() const { return view_renders_; }
  const PushGrid& push_grid() const { return grid_; }
  // the observation pixel under the mouse in the last frame, if any
  struct HoveredPixel {
    std::string image;  // "objects" or "bin"
    int row = 0, col = 0, value = 0;
    Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
  };
  const std::optional<HoveredPixel>& hovered_pixel() const { return hovered_pixel_; }
  const std::optional<Eigen::Vector2i>& hovered_cell() const { return hovered_cell_; }
  // where a push-grid cell's centre was drawn in the push panel last frame, if it was
  std::optional<Eigen::Vector2f> PushCellOnScreen(int ix, int iy) const;

 private:
  void SetScene(const scene::Scene& scene, const std::string& label, bool as_initial);
  void Observe();
  void DrawScenePanel();
  void DrawViewport();
  void DrawObservationPanel();
  void DrawPushPanel();
  void DrawPlanPanel();
  void DrawLogPanel();
  void HandleKeyboard();
  void Place(const char* panel);
  void Record(const std::string& name, bool enabled = true);
  void RenderView(int width_px, int height_px);
  // everything the 3d view depends on; the view is re-rendered only when this changes
  std::vector<double> ViewSignature(int width_px, int height_px) const;
  std::vector<double> last_view_signature_;
  long scene_version_ = 0;
  int view_renders_ = 0;
  std::vector<render::DrawItem> OverlayItems() const;
  void DrawGridOverlay(const ImageOnScreen& image, bool cells) const;
  void DrawPushArrow(const ImageOnScreen& image, const Eigen::Vector2i& start, const Eigen::Vector2i& end) const;
  void DrawObservationImage(const char* id, const Texture& texture, const cv::Mat& image,
                            const perception::GridSpec& grid, float width_px, bool grid_overlay);

  StudioConfig config_;
  std::unique_ptr<PushBackend> push_backend_;
  std::unique_ptr<PlanBackend> plan_backend_;
  PushGrid grid_;
  Log log_;
  WidgetRegistry widgets_;
  double time_s_ = 0.0;

  robot::RobotModel robot_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<perception::Observer> observer_;
  std::unique_ptr<ColorTarget> view_target_;
  OrbitCamera orbit_;
  render::Camera last_view_camera_;

  scene::Scene scene_, initial_scene_;
  std::string scene_path_;
  char path_buffer_[512] = {0};
  std::string generator_;
  int generator_blocks_ = 5, generator_seed_ = 0;
  std::string selected_;

  perception::Observation observation_;
  Texture objects_texture_, bin_texture_;
  float zoom_ = 1.0f;
  bool grid_on_observation_ = true, grid_in_3d_ = true;

  std::optional<Eigen::Vector2i> push_start_, push_end_;
  std::optional<Eigen::Vector2i> hovered_cell_;
  std::optional<HoveredPixel> hovered_pixel_;
  struct PushRecord {
    scene::Scene before;
    Eigen::VectorXd q_before;
    PushOutcome outcome;
  };
  std::vector<PushRecord> history_;
  Eigen::VectorXd robot_q_;  // where the robot stands between pushes (full positions)
  std::optional<PushOutcome> last_push_;
  Texture before_objects_, after_objects_, before_bin_, after_bin_;
  ImageOnScreen push_image_;

  Plan plan_;
  bool solving_ = false;
  double solve_started_s_ = 0.0;  // wall clock
  void StepSolver();
  int plan_action_ = -1;
  int plan_step_ = 0;
  bool playing_ = false;
  double play_accumulator_ = 0.0;
};

}  // namespace pushtamp::ui
