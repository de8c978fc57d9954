#pragma once

// what every panel of the studio shares: the scene, the robot, the observation, the selection
// (push cells, the picked body), the push history and the plan. panels read it and change it
// through its actions; nothing here draws. background work hands its results back through
// ui/jobs.h, which applies them to this state on the ui thread.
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
#include "ui/gamepad.h"
#include "ui/push_backend.h"
#include "ui/pusher_view.h"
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

// one executed push and what undoing it restores
struct PushRecord {
  scene::Scene before;
  Eigen::VectorXd q_before;
  PushOutcome outcome;
};

// the observation pixel under the mouse in the last frame
struct HoveredPixel {
  std::string image;  // "objects" or "bin"
  int row = 0, col = 0, value = 0;
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
};

// the plan as the panels show it: the solver's result and where playback stands
struct PlanView {
  Plan plan;
  int action = -1;  // the selected action, -1 = none
  int step = 0;     // trajectory step over all actions, or the executed run's frame
  bool playing = false;
  double play_accumulator = 0.0;
  // the plan as physics ran it (a hybrid run's execution, with its trace): while it has frames and
  // `planned` is off, playback runs through its frames instead of the planned trajectory
  std::optional<ExecutedRun> executed;
  bool planned = false;  // with an executed run: play the planned trajectory instead
  bool replaying_executed() const { return executed && !executed->frames.empty() && !planned; }
  // the executed run's frames, or the trajectory's steps
  int total_steps() const;
  // what plays: "executed (physics)" or "planned"
  const char* replay_label() const { return replaying_executed() ? "executed (physics)" : "planned"; }
};

struct MetricsTable;  // ui/metrics_csv.h
class StudioState;
template <class State>
class BasicJobQueue;
using JobQueue = BasicJobQueue<StudioState>;  // ui/jobs.h

class StudioState {
 public:
  // loads the robot, makes the renderer and the observer (needs a current gl 3.3 context) and
  // the backends; the scene stays empty until SetScene
  StudioState(StudioConfig config, const PushBackendFactory& push, const PlanBackendFactory& plan);
  ~StudioState();
  StudioState(const StudioState&) = delete;
  StudioState& operator=(const StudioState&) = delete;

  // ---- resources ----
  StudioConfig config;
  Log log;
  WidgetRegistry widgets;  // where each named widget was drawn in the last frame
  double time_s = 0.0;     // studio time: the sum of frame times
  robot::RobotModel robot;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<perception::Observer> observer;
  std::unique_ptr<PushBackend> push_backend;
  std::unique_ptr<PlanBackend> plan_backend;
  PushGrid grid;

  // ---- the scene ----
  scene::Scene scene, initial_scene;
  long scene_version = 0;  // bumped by every change of `scene`
  std::string scene_path;
  std::string generator;  // what the scene panel generates
  int generator_blocks = 5, generator_seed = 0;
  perception::Observation observation;  // of `scene`
  Texture objects_texture, bin_texture;  // its two images, uploaded with it
  Eigen::VectorXd robot_q;              // where the robot stands between pushes (full positions)

  // ---- the selection ----
  std::string selected;  // body picked in the 3d view ("" none)
  std::optional<Eigen::Vector2i> push_start, push_end;

  // ---- the history ----
  std::vector<PushRecord> history;
  std::optional<PushOutcome> last_push;
  long push_version = 0;  // bumped whenever last_push changes

  // ---- the plan ----
  PlanView plan;
  bool solving = false;          // the plan solve job runs
  double solve_started_s = 0.0;  // wall clock
  long solve_id = 0;             // which solve a finished job belongs to
  std::shared_ptr<LiveSolverBox> plan_live = std::make_shared<LiveSolverBox>();

  // ---- the pusher and hybrid panels ----
  PusherView pusher;
  HybridView hybrid;
  struct HybridSettings {
    std::string pusher = "learned";  // learned | heuristic | random | none
    double budget_s = 60.0;          // wall clock for the whole run (pauses between steps count)
    int max_pushes = 10;
  } hybrid_settings;

  std::string metrics_path;  // the training monitor's metrics.csv
  // the table the training monitor shows: its last read of the file (null before the first)
  std::shared_ptr<const MetricsTable> metrics;

  // the studio's job queue (set by the Studio)
  JobQueue* jobs = nullptr;

  // ---- teleoperation (ui/panels/teleop_panel.cpp) ----
  std::string record_path;  // pushtamp-studio --record: the teleop panel records from the first frame
  // the first connected gamepad, polled by the windowed host each frame (a script's `gamepad`
  // step headless); none when no joystick is a gamepad
  std::optional<GamepadInput> gamepad;

  // ---- the 3d view ----
  OrbitCamera view_camera;
  int view_renders = 0;  // how many times the 3d view was rendered (skipped while nothing changed)
  std::string view_replay_label;  // what the 3d view said plays, last frame ("" with no plan)

  // ---- what the panels drew last frame (scripts and tests aim at these) ----
  std::optional<HoveredPixel> hovered_pixel;
  std::optional<Eigen::Vector2i> hovered_cell;
  ImageOnScreen push_image;  // the push panel's grid image

  // ---- actions: panels, keys and scripts go through these; false (and a log error) on failure ----
  // replaces the scene (as the new initial one: clears the history and the cells); drops the plan
  void SetScene(const scene::Scene& scene, const std::string& label, bool as_initial);
  bool LoadScene(const std::string& path);
  bool SaveScene(const std::string& path);
  bool GenerateScene(const std::string& generator, int num_blocks, int seed);
  // shows a scene made by `generator` (GenerateScene, or a job that made it off the ui thread)
  void AdoptGeneratedScene(const scene::Scene& scene, const std::string& generator, int num_blocks, int seed);
  void ResetScene();
  void ClickCell(int ix, int iy);  // start, then end, then start again
  void ClearCells();
  std::optional<PushCells> push_cells() const;
  // the push of the cells runs on a worker ("push.execute", from robot_q); the scene changes
  // when its result is applied in a later frame (dropped if the scene changed meanwhile).
  // false (and a log error) when it cannot start
  bool ExecutePush();
  bool executing_push() const;
  // commits a push executed elsewhere (a previewed proposal) as if executed here
  void CommitPush(const PushOutcome& outcome, const std::string& label);
  // shows a plan for the current scene and plays it from the start
  void ShowPlan(Plan plan, bool play);
  // the same for a plan that was executed: its trace plays (from the current scene, the one the
  // execution started from), the planned trajectory one click away (ShowPlanned)
  void ShowExecutedPlan(Plan plan, ExecutedRun run, bool play);
  // with an executed plan: play the planned trajectory (true) or the executed physics (false),
  // from the start, paused
  void ShowPlanned(bool planned);
  // pauses the executed run at its failure's frame; false (and a warning) when none failed
  bool JumpToFailure();
  bool UndoPush();
  void Select(const std::string& body);  // "" clears
  // the box of a block, wall or the plate by name; nullptr if none
  const scene::Box* FindBody(const std::string& name) const;

  // the solver: a background job ("plan.solve") steps the plan backend until done or cancelled
  bool SolvePlan();
  void CancelSolve();
  void StepPlan(int delta);
  void TogglePlay();
  void AdvancePlayback(float dt_s);

  // what the 3d view draws: the executed run's measured joints at the current frame, else the
  // plan's trajectory at the current step, else robot_q
  Eigen::VectorXd DisplayedRobotPositions() const;
  // the scene as the 3d view draws it: replaying an executed run, every cube and wall where bullet
  // had it at the frame; with a plan, blocks picked so far ride in the hand or stand where they
  // were placed at the current step
  scene::Scene DisplayedScene() const;

 private:
  void Observe();
};

// "p_WB = (...) m  yaw ... deg  q_wxyz = (...)"
std::string FormatPose(const scene::Box& box);
// seconds on the steady clock
double WallClockS();

}  // namespace pushtamp::ui
