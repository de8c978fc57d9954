#include "ui/studio_state.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/common/error.h"
#include "engine/render/gl.h"
#include "engine/scene/scene_generators.h"
#include "engine/sim/dropped_scene.h"
#include "engine/scene/scene_json.h"
#include "ui/jobs.h"

namespace pushtamp::ui {

Eigen::Vector2f ImageOnScreen::ToScreen(const Eigen::Vector2d& xy_m) const {
  const double fc = (max_xy_m.y() - xy_m.y()) / (max_xy_m.y() - min_xy_m.y());
  const double fr = (max_xy_m.x() - xy_m.x()) / (max_xy_m.x() - min_xy_m.x());
  return Eigen::Vector2f(x0 + static_cast<float>(fc) * w, y0 + static_cast<float>(fr) * h);
}

Eigen::Vector2d ImageOnScreen::ToWorld(float sx, float sy) const {
  const double fc = (sx - x0) / w, fr = (sy - y0) / h;
  return Eigen::Vector2d(max_xy_m.x() - fr * (max_xy_m.x() - min_xy_m.x()),
                         max_xy_m.y() - fc * (max_xy_m.y() - min_xy_m.y()));
}

float PusherView::StartProbability(int cell) const {
  if (cells <= 0 || cell < 0 || cell >= cells) return 0.0F;
  float p = 0.0F;
  for (int e = 0; e < cells; ++e) p += joint[static_cast<size_t>(cell) * cells + e];
  return p;
}

float PusherView::EndProbability(int start_cell, int end_cell) const {
  const float ps = StartProbability(start_cell);
  if (ps <= 0.0F || end_cell < 0 || end_cell >= cells) return 0.0F;
  return joint[static_cast<size_t>(start_cell) * cells + end_cell] / ps;
}

int PlanView::total_steps() const {
  if (replaying_executed()) return static_cast<int>(executed->frames.size());
  int n = 0;
  for (const auto& a : plan.actions) n += static_cast<int>(a.trajectory.size());
  return n;
}

std::string FormatPose(const scene::Box& box) {
  const Eigen::Vector3d p = box.p_WB;
  const Eigen::Vector3d rpy = box.q_WB.toRotationMatrix().eulerAngles(2, 1, 0);
  char text[200];
  std::snprintf(text, sizeof(text), "p_WB = (%.4f, %.4f, %.4f) m   yaw %.1f deg   q_wxyz = (%.3f, %.3f, %.3f, %.3f)",
                p.x(), p.y(), p.z(), rpy[0] * 180.0 / 3.14159265358979, box.q_WB.w(), box.q_WB.x(), box.q_WB.y(),
                box.q_WB.z());
  return text;
}

double WallClockS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

StudioState::StudioState(StudioConfig c, const PushBackendFactory& push, const PlanBackendFactory& plan_factory)
    : config(std::move(c)), log(config.log_max_lines), robot(robot::RobotModel::LoadDefault()) {
  view_camera = OrbitCamera::FromDefaults(config.view);
  generator = config.generator;
  generator_blocks = config.generator_blocks;
  generator_seed = config.generator_seed;
  renderer = std::make_unique<render::Renderer>();
  observer = std::make_unique<perception::Observer>(perception::DefaultObservationConfig());
  push_backend = push(config, robot, *observer);
  plan_backend = plan_factory(robot);
  grid = push_backend->grid();
}

StudioState::~StudioState() {
  // the backends hold references to the robot and the observer: they go first
  push_backend.reset();
  plan_backend.reset();
  observer.reset();
  renderer.reset();
}

void StudioState::SetScene(const scene::Scene& s, const std::string& label, bool as_initial) {
  scene = s;
  ++scene_version;
  if (as_initial) {
    const Eigen::VectorXd q_arm = Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7);
    robot_q = robot.FullPositions(q_arm, scene.robot.finger_m);
    initial_scene = s;
    history.clear();
    last_push.reset();
    ++push_version;
    push_start.reset();
    push_end.reset();
  }
  // a plan belongs to the scene it was solved for
  if (solving) CancelSolve();
  plan = PlanView{};
  if (!selected.empty() && !scene.FindBlock(selected)) selected.clear();
  Observe();
  log.Info(label);
}

void StudioState::Observe() {
  observation = observer->Observe(scene);
  objects_texture.Upload(observation.objects);
  bin_texture.Upload(observation.bin);
}

bool StudioState::LoadScene(const std::string& path) {
  try {
    const scene::Scene s = scene::LoadScene(path);
    scene_path = path;
    SetScene(s, "loaded " + path + " (" + std::to_string(s.blocks.size()) + " blocks)", true);
    return true;
  } catch (const std::exception& e) {
    log.Error(std::string("load failed: ") + e.what());
    return false;
  }
}

bool StudioState::SaveScene(const std::string& path) {
  try {
    scene::SaveScene(scene, path);
    scene_path = path;
    log.Info("saved " + path);
    return true;
  } catch (const std::exception& e) {
    log.Error(std::string("save failed: ") + e.what());
    return false;
  }
}

void StudioState::AdoptGeneratedScene(const scene::Scene& s, const std::string& gen, int num_blocks, int seed) {
  // the scene panel shows what made the scene
  generator = gen;
  generator_blocks = num_blocks;
  generator_seed = seed;
  SetScene(s, "generated " + gen + ", " + std::to_string(num_blocks) + " blocks, seed " + std::to_string(seed), true);
}

bool StudioState::GenerateScene(const std::string& gen, int num_blocks, int seed) {
  try {
    AdoptGeneratedScene(
        sim::GenerateScene(gen, num_blocks, static_cast<std::uint64_t>(seed), scene::DefaultGeneratorConfig()), gen,
        num_blocks, seed);
    return true;
  } catch (const std::exception& e) {
    log.Error(std::string("generate failed: ") + e.what());
    return false;
  }
}

void StudioState::ResetScene() {
  const scene::Scene s = initial_scene;
  SetScene(s, "reset to the scene as loaded", true);
}

void StudioState::ClickCell(int ix, int iy) {
  if (!grid.Contains(ix, iy)) {
    log.Error("cell (" + std::to_string(ix) + ", " + std::to_string(iy) + ") is outside the " +
              std::to_string(grid.nx) + " x " + std::to_string(grid.ny) + " push grid");
    return;
  }
  if (!push_start || push_end) {
    push_start = Eigen::Vector2i(ix, iy);
    push_end.reset();
    log.Info("push start cell (" + std::to_string(ix) + ", " + std::to_string(iy) + ")");
  } else {
    push_end = Eigen::Vector2i(ix, iy);
    log.Info("push end cell (" + std::to_string(ix) + ", " + std::to_string(iy) + ")");
  }
}

void StudioState::ClearCells() {
  push_start.reset();
  push_end.reset();
}

std::optional<PushCells> StudioState::push_cells() const {
  if (!push_start || !push_end) return std::nullopt;
  return PushCells{push_start->x(), push_start->y(), push_end->x(), push_end->y()};
}

bool StudioState::ExecutePush() {
  const auto cells = push_cells();
  if (!cells) {
    log.Error("execute push: pick a start and an end cell first");
    return false;
  }
  if (!push_backend->available()) {
    log.Error(push_backend->status());
    return false;
  }
  if (!jobs || jobs->busy("push.execute")) {
    log.Error("execute push: the last push is still running");
    return false;
  }
  // the worker gets copies; the backend is used on that worker only
  PushBackend* backend = push_backend.get();
  const scene::Scene scene_copy = scene;
  const Eigen::VectorXd q_copy = robot_q;
  const PushCells c = *cells;
  const long version = scene_version;
  log.Info("executing push (" + std::to_string(c.sx) + "," + std::to_string(c.sy) + ")->(" + std::to_string(c.ex) +
           "," + std::to_string(c.ey) + ") in the background");
  jobs->Submit("push.execute", [backend, scene_copy, q_copy, c, version](const CancelFlag&) -> JobQueue::Apply {
    PushOutcome outcome;
    try {
      outcome = backend->Execute(scene_copy, c, q_copy);
    } catch (const std::exception& e) {
      const std::string what = e.what();
      return [what](StudioState& s) { s.log.Error("push failed: " + what); };
    }
    return [outcome = std::move(outcome), scene_copy, q_copy, c, version](StudioState& s) {
      if (version != s.scene_version) {
        s.log.Warning("push result dropped: the scene changed while it ran");
        return;
      }
      s.history.push_back(PushRecord{scene_copy, q_copy, outcome});
      if (outcome.q_after.size() == s.robot_q.size()) s.robot_q = outcome.q_after;
      s.last_push = outcome;
      ++s.push_version;
      char text[160];
      std::snprintf(text, sizeof(text), "push (%d,%d)->(%d,%d): %s  [Valid_i %d, Valid_e %d, Valid_c %d]", c.sx, c.sy,
                    c.ex, c.ey, outcome.valid ? "valid" : "invalid", outcome.valid_i.ok, outcome.valid_e.ok,
                    outcome.valid_c.ok);
      s.SetScene(outcome.after, text, false);
      s.log.Info("  Valid_i: " + outcome.valid_i.reason + "; Valid_e: " + outcome.valid_e.reason + "; Valid_c: " +
                 outcome.valid_c.reason + (outcome.scene_reset ? " (scene put back: a wall was hit)" : ""));
      if (!outcome.timing.empty()) s.log.Info("  " + outcome.timing);
    };
  });
  return true;
}

bool StudioState::executing_push() const { return jobs && jobs->busy("push.execute"); }

bool StudioState::UndoPush() {
  if (history.empty()) {
    log.Warning("undo: no push to undo");
    return false;
  }
  const PushRecord record = history.back();
  history.pop_back();
  last_push.reset();
  if (!history.empty()) last_push = history.back().outcome;
  ++push_version;
  SetScene(record.before, "undid the last push", false);
  robot_q = record.q_before;
  return true;
}

const scene::Box* StudioState::FindBody(const std::string& name) const {
  if (name.empty()) return nullptr;
  if (const scene::Box* b = scene.FindBlock(name)) return b;
  for (const auto& w : scene.walls) {
    if (w.name == name) return &w;
  }
  if (scene.plate.name == name) return &scene.plate;
  return nullptr;
}

void StudioState::Select(const std::string& body) {
  if (body == selected) return;
  selected = body;
  if (body.empty()) {
    log.Info("selection cleared");
    return;
  }
  const scene::Box* box = FindBody(body);
  log.Info("selected " + body + (box ? ": " + FormatPose(*box) : ""));
}

bool StudioState::SolvePlan() {
  if (!plan_backend->available()) {
    log.Error(plan_backend->status());
    return false;
  }
  if (solving) return true;
  if (!jobs || jobs->busy("plan.solve")) {
    log.Error("solve: the last solve is still stopping");
    return false;
  }
  plan = PlanView{};
  solving = true;
  solve_started_s = WallClockS();
  const long id = ++solve_id;
  log.Info("solving (" + plan_backend->status() + ")");
  // the backend is stepped on the worker only: the ui reads the live box, never the backend
  PlanBackend* backend = plan_backend.get();
  std::shared_ptr<LiveSolverBox> live = plan_live;
  const scene::Scene scene_copy = scene;
  const double started = solve_started_s;
  jobs->Submit("plan.solve", [backend, live, scene_copy, id, started](const CancelFlag& cancel) -> JobQueue::Apply {
    LiveSolver view;
    view.active = true;
    live->Set(view);
    try {
      backend->Start(scene_copy);
      bool done = false;
      while (!done && !cancel.cancelled()) {
        done = backend->Step();
        backend->Introspect(&view.optimistic_plan, &view.stream_plan, &view.bindings);
        view.progress = backend->Progress();
        live->Set(view);
      }
    } catch (...) {
      live->SetActive(false);
      throw;
    }
    live->SetActive(false);
    if (cancel.cancelled()) {
      const std::string progress = backend->Progress();
      return [progress, started](StudioState& s) {
        s.log.Warning("solve cancelled after " + std::to_string(WallClockS() - started) + " s: " + progress);
      };
    }
    Plan result = backend->Result();
    return [result = std::move(result), id, started](StudioState& s) {
      if (id != s.solve_id || !s.solving) return;  // cancelled meanwhile
      s.solving = false;
      s.plan = PlanView{};
      s.plan.plan = result;
      s.plan.action = result.actions.empty() ? -1 : 0;
      char text[80];
      std::snprintf(text, sizeof(text), " (%.1f s)", WallClockS() - started);
      if (result.actions.empty()) {
        s.log.Warning("no plan: " + result.summary + text);
      } else {
        s.log.Info("plan: " + std::to_string(result.actions.size()) + " actions, " + result.summary + text);
      }
    };
  });
  return true;
}

void StudioState::CancelSolve() {
  if (!solving) return;
  solving = false;
  ++solve_id;
  if (jobs) jobs->Cancel("plan.solve");
}

void StudioState::CommitPush(const PushOutcome& outcome, const std::string& label) {
  history.push_back(PushRecord{scene, robot_q, outcome});
  last_push = outcome;
  ++push_version;
  SetScene(outcome.after, label, false);
}

void StudioState::ShowPlan(Plan p, bool play) {
  plan = PlanView{};
  plan.plan = std::move(p);
  plan.action = plan.plan.actions.empty() ? -1 : 0;
  plan.playing = play && plan.total_steps() > 0;
}

void StudioState::ShowExecutedPlan(Plan p, ExecutedRun run, bool play) {
  ShowPlan(std::move(p), false);
  plan.executed = std::move(run);
  plan.playing = play && plan.total_steps() > 0;
  if (plan.replaying_executed()) StepPlan(0);
}

void StudioState::ShowPlanned(bool planned) {
  if (!plan.executed || planned == plan.planned) return;
  plan.planned = planned;
  plan.step = 0;
  plan.playing = false;
  plan.play_accumulator = 0.0;
  if (plan.total_steps() > 0) StepPlan(0);
  log.Info(std::string("3d view: playing the ") + plan.replay_label() + " run");
}

bool StudioState::JumpToFailure() {
  if (!plan.executed || plan.executed->failure_frame < 0) {
    log.Warning("no failure to show: the plan's execution did not fail");
    return false;
  }
  ShowPlanned(false);
  plan.playing = false;
  plan.step = 0;
  StepPlan(plan.executed->failure_frame);
  return true;
}

void StudioState::StepPlan(int delta) {
  const int total = plan.total_steps();
  if (total == 0) {
    log.Warning("step: no plan trajectory (" + plan_backend->status() + ")");
    return;
  }
  plan.step = std::clamp(plan.step + delta, 0, total - 1);
  if (plan.replaying_executed()) {
    // the frame's action (the settle at the end belongs to none: the last one stays selected)
    const int a = plan.executed->frames[plan.step].action;
    if (a >= 0 && a < static_cast<int>(plan.plan.actions.size())) plan.action = a;
    return;
  }
  // the action that owns this step
  int n = 0;
  for (int i = 0; i < static_cast<int>(plan.plan.actions.size()); ++i) {
    n += static_cast<int>(plan.plan.actions[i].trajectory.size());
    if (plan.step < n) {
      plan.action = i;
      break;
    }
  }
}

void StudioState::TogglePlay() {
  if (plan.total_steps() == 0) {
    plan.playing = false;
    log.Warning("play: no plan trajectory (" + plan_backend->status() + ")");
    return;
  }
  plan.playing = !plan.playing;
  plan.play_accumulator = 0.0;
}

void StudioState::AdvancePlayback(float dt_s) {
  if (!plan.playing) return;
  // an executed run plays in simulated time, a planned trajectory at the config's steps a second
  const double rate = plan.replaying_executed() ? plan.executed->rate_hz : config.playback_steps_per_s;
  plan.play_accumulator += dt_s * rate;
  const int steps = static_cast<int>(plan.play_accumulator);
  if (steps <= 0) return;
  plan.play_accumulator -= steps;
  StepPlan(steps);
  if (plan.step >= plan.total_steps() - 1) plan.playing = false;
}

Eigen::VectorXd StudioState::DisplayedRobotPositions() const {
  if (plan.replaying_executed()) {
    const Eigen::VectorXd& q = plan.executed->frames[std::clamp(plan.step, 0, plan.total_steps() - 1)].q;
    return q.size() == robot.tree.num_positions() ? q : robot_q;
  }
  int n = 0;
  for (const auto& a : plan.plan.actions) {
    for (const auto& q : a.trajectory) {
      if (n++ == plan.step && q.size() == robot.tree.num_positions()) return q;
    }
  }
  return robot_q;
}

scene::Scene StudioState::DisplayedScene() const {
  if (plan.replaying_executed()) return plan.executed->SceneAt(scene, std::clamp(plan.step, 0, plan.total_steps() - 1));
  scene::Scene shown = scene;
  if (plan.plan.actions.empty() || plan.action < 0) return shown;
  // replay the actions up to the current step: which block is held, where placed ones stand
  std::string held;
  Eigen::Isometry3d X_TB = Eigen::Isometry3d::Identity();
  int first = 0;
  for (int i = 0; i < static_cast<int>(plan.plan.actions.size()); ++i) {
    const PlanAction& a = plan.plan.actions[i];
    const int n = static_cast<int>(a.trajectory.size());
    const bool current = plan.step < first + n;
    const int k = current ? plan.step - first : n;  // trajectory index reached in this action
    if (a.attach_index >= 0 && k >= a.attach_index) {
      held = a.object;
      X_TB = a.X_TB;
    }
    if (a.detach_index >= 0 && k >= a.detach_index) {
      if (held == a.object) held.clear();
      if (scene::Box* b = shown.FindBlock(a.object)) b->set_X_WB(a.X_WO);
    }
    if (current) break;
    first += n;
  }
  if (!held.empty()) {
    if (scene::Box* b = shown.FindBlock(held)) b->set_X_WB(robot.ToolPose(DisplayedRobotPositions()) * X_TB);
  }
  return shown;
}

}  // namespace pushtamp::ui
