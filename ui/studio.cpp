#include "ui/studio.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <imgui.h>

#include "engine/common/error.h"
#include "engine/render/gl.h"
#include "engine/render/scene_draw.h"
#include "engine/scene/scene_generators.h"
#include "engine/scene/scene_json.h"
#include "ui/keys.h"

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

namespace {

ImU32 ToImColour(const Eigen::Vector4f& c) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c.x(), c.y(), c.z(), c.w())); }
ImVec4 ToImVec4(const Eigen::Vector4f& c) { return ImVec4(c.x(), c.y(), c.z(), c.w()); }

render::ScenePalette PaletteFrom(const StudioConfig& c) {
  render::ScenePalette p;
  p.floor = c.Colour("floor");
  p.wall = c.Colour("wall");
  p.block = c.Colour("block");
  p.plate = c.Colour("plate");
  return p;
}

// a thin box from a to b (world), of the given width and height
render::DrawItem Segment(int mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width_m,
                         double height_m, const Eigen::Vector4f& rgba) {
  render::DrawItem item;
  item.mesh = mesh;
  const Eigen::Vector3d d = b - a;
  const double yaw = std::atan2(d.y(), d.x());
  item.X_WM.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  item.X_WM.translation() = 0.5 * (a + b);
  item.scale_M = Eigen::Vector3f(static_cast<float>(std::max(d.head<2>().norm(), 1e-4)), static_cast<float>(width_m),
                                 static_cast<float>(height_m));
  item.rgba = rgba;
  return item;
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

}  // namespace

Studio::Studio(StudioConfig config, const std::string& scene_path, const PushBackendFactory& push,
               const PlanBackendFactory& plan)
    : config_(std::move(config)), log_(config_.log_max_lines), robot_(robot::RobotModel::LoadDefault()) {
  generator_ = config_.generator;
  generator_blocks_ = config_.generator_blocks;
  generator_seed_ = config_.generator_seed;
  zoom_ = config_.zoom;
  orbit_ = OrbitCamera::FromDefaults(config_.view);
  renderer_ = std::make_unique<render::Renderer>();
  observer_ = std::make_unique<perception::Observer>(perception::DefaultObservationConfig());
  push_backend_ = push(config_, robot_, *observer_);
  plan_backend_ = plan(robot_);
  grid_ = push_backend_->grid();
  log_.Info("gl: " + std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))));
  log_.Info(push_backend_->status());
  log_.Info(plan_backend_->status());
  if (!scene_path.empty()) {
    // a bad file at start-up is the caller's error: let it throw
    scene::Scene s = scene::LoadScene(scene_path);
    set_scene_path(scene_path);
    SetScene(s, "loaded " + scene_path, true);
  } else {
    const scene::Scene s =
        scene::Generate(generator_, generator_blocks_, generator_seed_, scene::DefaultGeneratorConfig());
    set_scene_path("scene.json");
    SetScene(s, "generated default scene: " + generator_ + ", " + std::to_string(generator_blocks_) +
                    " blocks, seed " + std::to_string(generator_seed_),
             true);
  }
}

Studio::~Studio() {
  // the backends hold references to the robot and the observer: they go first
  push_backend_.reset();
  plan_backend_.reset();
  view_target_.reset();
  observer_.reset();
  renderer_.reset();
  // a deleted program stays current until another is used; imgui's backend restores the
  // current program after drawing, so leave none current rather than a dead one
  glUseProgram(0);
}

void Studio::set_scene_path(const std::string& path) {
  scene_path_ = path;
  std::snprintf(path_buffer_, sizeof(path_buffer_), "%s", path.c_str());
}

void Studio::SetScene(const scene::Scene& s, const std::string& label, bool as_initial) {
  scene_ = s;
  ++scene_version_;
  if (as_initial) {
    const Eigen::VectorXd q_arm = Eigen::Map<const Eigen::VectorXd>(scene_.robot.q_rad.data(), 7);
    robot_q_ = robot_.FullPositions(q_arm, scene_.robot.finger_m);
    initial_scene_ = s;
    history_.clear();
    last_push_.reset();
    push_start_.reset();
    push_end_.reset();
  }
  // a plan belongs to the scene it was solved for
  if (solving_) CancelSolve();
  plan_ = Plan{};
  plan_step_ = 0;
  plan_action_ = -1;
  playing_ = false;
  if (!selected_.empty() && !scene_.FindBlock(selected_)) selected_.clear();
  Observe();
  log_.Info(label);
}

void Studio::Observe() {
  observation_ = observer_->Observe(scene_);
  objects_texture_.Upload(observation_.objects);
  bin_texture_.Upload(observation_.bin);
}

bool Studio::LoadScene(const std::string& path) {
  try {
    const scene::Scene s = scene::LoadScene(path);
    set_scene_path(path);
    SetScene(s, "loaded " + path + " (" + std::to_string(s.blocks.size()) + " blocks)", true);
    return true;
  } catch (const std::exception& e) {
    log_.Error(std::string("load failed: ") + e.what());
    return false;
  }
}

bool Studio::SaveScene(const std::string& path) {
  try {
    scene::SaveScene(scene_, path);
    set_scene_path(path);
    log_.Info("saved " + path);
    return true;
  } catch (const std::exception& e) {
    log_.Error(std::string("save failed: ") + e.what());
    return false;
  }
}

bool Studio::GenerateScene(const std::string& generator, int num_blocks, int seed) {
  try {
    const scene::Scene s = scene::Generate(generator, num_blocks, static_cast<std::uint64_t>(seed),
                                           scene::DefaultGeneratorConfig());
    // the scene panel shows what made the scene
    generator_ = generator;
    generator_blocks_ = num_blocks;
    generator_seed_ = seed;
    SetScene(s,
             "generated " + generator + ", " + std::to_string(num_blocks) + " blocks, seed " + std::to_string(seed),
             true);
    return true;
  } catch (const std::exception& e) {
    log_.Error(std::string("generate failed: ") + e.what());
    return false;
  }
}

void Studio::ResetScene() {
  const scene::Scene s = initial_scene_;
  SetScene(s, "reset to the scene as loaded", true);
}

void Studio::ClickCell(int ix, int iy) {
  if (!grid_.Contains(ix, iy)) {
    log_.Error("cell (" + std::to_string(ix) + ", " + std::to_string(iy) + ") is outside the " +
               std::to_string(grid_.nx) + " x " + std::to_string(grid_.ny) + " push grid");
    return;
  }
  if (!push_start_ || push_end_) {
    push_start_ = Eigen::Vector2i(ix, iy);
    push_end_.reset();
    log_.Info("push start cell (" + std::to_string(ix) + ", " + std::to_string(iy) + ")");
  } else {
    push_end_ = Eigen::Vector2i(ix, iy);
    log_.Info("push end cell (" + std::to_string(ix) + ", " + std::to_string(iy) + ")");
  }
}

void Studio::ClearCells() {
  push_start_.reset();
  push_end_.reset();
}

std::optional<PushCells> Studio::push_cells() const {
  if (!push_start_ || !push_end_) return std::nullopt;
  return PushCells{push_start_->x(), push_start_->y(), push_end_->x(), push_end_->y()};
}

bool Studio::ExecutePush() {
  const auto cells = push_cells();
  if (!cells) {
    log_.Error("execute push: pick a start and an end cell first");
    return false;
  }
  if (!push_backend_->available()) {
    log_.Error(push_backend_->status());
    return false;
  }
  try {
    PushOutcome outcome = push_backend_->Execute(scene_, *cells, robot_q_);
    history_.push_back(PushRecord{scene_, robot_q_, outcome});
    if (outcome.q_after.size() == robot_q_.size()) robot_q_ = outcome.q_after;
    last_push_ = outcome;
    before_objects_.Upload(outcome.objects_before);
    after_objects_.Upload(outcome.objects_after);
    before_bin_.Upload(outcome.bin_before);
    after_bin_.Upload(outcome.bin_after);
    char text[160];
    std::snprintf(text, sizeof(text), "push (%d,%d)->(%d,%d): %s  [Valid_i %d, Valid_e %d, Valid_c %d]", cells->sx,
                  cells->sy, cells->ex, cells->ey, outcome.valid ? "valid" : "invalid", outcome.valid_i.ok,
                  outcome.valid_e.ok, outcome.valid_c.ok);
    SetScene(outcome.after, text, false);
    log_.Info("  Valid_i: " + outcome.valid_i.reason + "; Valid_e: " + outcome.valid_e.reason + "; Valid_c: " +
              outcome.valid_c.reason + (outcome.scene_reset ? " (scene put back: a wall was hit)" : ""));
    if (!outcome.timing.empty()) log_.Info("  " + outcome.timing);
    return true;
  } catch (const std::exception& e) {
    log_.Error(std::string("push failed: ") + e.what());
    return false;
  }
}

bool Studio::UndoPush() {
  if (history_.empty()) {
    log_.Warning("undo: no push to undo");
    return false;
  }
  const PushRecord record = history_.back();
  history_.pop_back();
  last_push_.reset();
  if (!history_.empty()) last_push_ = history_.back().outcome;
  if (last_push_) {
    before_objects_.Upload(last_push_->objects_before);
    after_objects_.Upload(last_push_->objects_after);
    before_bin_.Upload(last_push_->bin_before);
    after_bin_.Upload(last_push_->bin_after);
  }
  SetScene(record.before, "undid the last push", false);
  robot_q_ = record.q_before;
  return true;
}

void Studio::Select(const std::string& body) {
  if (body == selected_) return;
  selected_ = body;
  if (body.empty()) {
    log_.Info("selection cleared");
    return;
  }
  const scene::Box* box = scene_.FindBlock(body);
  if (!box) {
    for (const auto& w : scene_.walls) if (w.name == body) box = &w;
    if (scene_.plate.name == body) box = &scene_.plate;
  }
  log_.Info("selected " + body + (box ? ": " + FormatPose(*box) : ""));
}

namespace {
double WallClockS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

bool Studio::SolvePlan() {
  if (!plan_backend_->available()) {
    log_.Error(plan_backend_->status());
    return false;
  }
  if (solving_) return true;
  try {
    plan_ = Plan{};
    plan_step_ = 0;
    plan_action_ = -1;
    playing_ = false;
    plan_backend_->Start(scene_);
    solving_ = true;
    solve_started_s_ = WallClockS();
    log_.Info("solving (" + plan_backend_->status() + ")");
    return true;
  } catch (const std::exception& e) {
    log_.Error(std::string("solve failed: ") + e.what());
    return false;
  }
}

void Studio::CancelSolve() {
  if (!solving_) return;
  solving_ = false;
  log_.Warning("solve cancelled after " + std::to_string(WallClockS() - solve_started_s_) + " s: " +
               plan_backend_->Progress());
}

void Studio::StepSolver() {
  // solver steps for up to a slice of wall time per frame, so the ui stays responsive
  constexpr double kSliceS = 0.05;
  const double frame_start = WallClockS();
  try {
    bool done = false;
    while (!done && WallClockS() - frame_start < kSliceS) done = plan_backend_->Step();
    if (!done) return;
    solving_ = false;
    plan_ = plan_backend_->Result();
    plan_step_ = 0;
    plan_action_ = plan_.actions.empty() ? -1 : 0;
    char text[80];
    std::snprintf(text, sizeof(text), " (%.1f s)", WallClockS() - solve_started_s_);
    if (plan_.actions.empty()) {
      log_.Warning("no plan: " + plan_.summary + text);
    } else {
      log_.Info("plan: " + std::to_string(plan_.actions.size()) + " actions, " + plan_.summary + text);
    }
  } catch (const std::exception& e) {
    solving_ = false;
    log_.Error(std::string("solve failed: ") + e.what());
  }
}

namespace {
int TotalSteps(const Plan& plan) {
  int n = 0;
  for (const auto& a : plan.actions) n += static_cast<int>(a.trajectory.size());
  return n;
}
}  // namespace

void Studio::StepPlan(int delta) {
  const int total = TotalSteps(plan_);
  if (total == 0) {
    log_.Warning("step: no plan trajectory (" + plan_backend_->status() + ")");
    return;
  }
  plan_step_ = std::clamp(plan_step_ + delta, 0, total - 1);
  // the action that owns this step
  int n = 0;
  for (int i = 0; i < static_cast<int>(plan_.actions.size()); ++i) {
    n += static_cast<int>(plan_.actions[i].trajectory.size());
    if (plan_step_ < n) {
      plan_action_ = i;
      break;
    }
  }
}

void Studio::TogglePlay() {
  if (TotalSteps(plan_) == 0) {
    playing_ = false;
    log_.Warning("play: no plan trajectory (" + plan_backend_->status() + ")");
    return;
  }
  playing_ = !playing_;
  play_accumulator_ = 0.0;
}

Eigen::VectorXd Studio::DisplayedRobotPositions() const {
  int n = 0;
  for (const auto& a : plan_.actions) {
    for (const auto& q : a.trajectory) {
      if (n++ == plan_step_ && q.size() == robot_.tree.num_positions()) return q;
    }
  }
  return robot_q_;
}

scene::Scene Studio::DisplayedScene() const {
  scene::Scene shown = scene_;
  if (plan_.actions.empty() || plan_action_ < 0) return shown;
  // replay the actions up to the current step: which block is held, where placed ones stand
  std::string held;
  Eigen::Isometry3d X_TB = Eigen::Isometry3d::Identity();
  int first = 0;
  for (int i = 0; i < static_cast<int>(plan_.actions.size()); ++i) {
    const PlanAction& a = plan_.actions[i];
    const int n = static_cast<int>(a.trajectory.size());
    const bool current = plan_step_ < first + n;
    const int k = current ? plan_step_ - first : n;  // trajectory index reached in this action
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
    if (scene::Box* b = shown.FindBlock(held)) b->set_X_WB(robot_.ToolPose(DisplayedRobotPositions()) * X_TB);
  }
  return shown;
}

std::optional<Eigen::Vector2f> Studio::PushCellOnScreen(int ix, int iy) const {
  if (!push_image_.valid() || !grid_.Contains(ix, iy)) return std::nullopt;
  return push_image_.ToScreen(grid_.CellCentre(ix, iy));
}

void Studio::Place(const char* panel) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const PanelRect r = config_.Panel(panel);
  ImGui::SetNextWindowPos(ImVec2(std::floor(r.x * display.x), std::floor(r.y * display.y)), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(std::floor(r.w * display.x), std::floor(r.h * display.y)), ImGuiCond_Always);
}

void Studio::Record(const std::string& name, bool enabled) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  widgets_.Record(name, WidgetRect{a.x, a.y, b.x, b.y, enabled});
}

void Studio::Frame(float dt_s) {
  ImGui::GetIO().FontGlobalScale = config_.font_scale;
  time_s_ += dt_s;
  log_.set_time_s(time_s_);
  widgets_.Clear();
  // playback advances before drawing so the view shows the new step
  if (playing_) {
    play_accumulator_ += dt_s * config_.playback_steps_per_s;
    const int steps = static_cast<int>(play_accumulator_);
    if (steps > 0) {
      play_accumulator_ -= steps;
      StepPlan(steps);
      if (plan_step_ >= TotalSteps(plan_) - 1) playing_ = false;
    }
  }
  if (solving_) StepSolver();
  HandleKeyboard();
  DrawScenePanel();
  DrawPlanPanel();
  DrawViewport();
  DrawLogPanel();
  DrawObservationPanel();
  DrawPushPanel();
}

void Studio::HandleKeyboard() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.KeyCtrl && ImGui::IsKeyPressed(keys::kS, false)) SaveScene(scene_path_);
  if (io.WantTextInput || io.KeyCtrl) return;
  if (ImGui::IsKeyPressed(keys::kSpace, false)) TogglePlay();
  if (ImGui::IsKeyPressed(keys::kRight, true)) StepPlan(+1);
  if (ImGui::IsKeyPressed(keys::kLeft, true)) StepPlan(-1);
  if (ImGui::IsKeyPressed(keys::kR, false)) ResetScene();
}

// ---- scene panel ----

void Studio::DrawScenePanel() {
  Place("scene");
  ImGui::Begin("Scene", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputText("##path", path_buffer_, sizeof(path_buffer_))) scene_path_ = path_buffer_;
  Record("scene.path");
  if (ImGui::Button("Load")) LoadScene(path_buffer_);
  Record("scene.load");
  ImGui::SameLine();
  if (ImGui::Button("Save")) SaveScene(path_buffer_);
  Record("scene.save");
  ImGui::SameLine();
  if (ImGui::Button("Reset")) ResetScene();
  Record("scene.reset");
  ImGui::Separator();
  const char* generators[] = {"uniform", "interlock"};
  int current = generator_ == "uniform" ? 0 : 1;
  ImGui::SetNextItemWidth(110);
  if (ImGui::Combo("generator", &current, generators, 2)) generator_ = generators[current];
  Record("scene.generator");
  ImGui::SetNextItemWidth(110);
  ImGui::InputInt("blocks", &generator_blocks_);
  generator_blocks_ = std::clamp(generator_blocks_, 1, 16);
  Record("scene.blocks");
  ImGui::SetNextItemWidth(110);
  ImGui::InputInt("seed", &generator_seed_);
  generator_seed_ = std::max(generator_seed_, 0);
  Record("scene.seed");
  if (ImGui::Button("Generate")) GenerateScene(generator_, generator_blocks_, generator_seed_);
  Record("scene.generate");
  ImGui::Separator();
  ImGui::Text("%d blocks, %s seed %llu", static_cast<int>(scene_.blocks.size()),
              scene_.provenance.generator.empty() ? "hand-made" : scene_.provenance.generator.c_str(),
              scene_.provenance.seed);
  ImGui::Text("pushes: %d", num_pushes());
  if (selected_.empty()) {
    ImGui::TextDisabled("click a block in the 3D view");
  } else {
    ImGui::Text("selected: %s", selected_.c_str());
  }
  ImGui::End();
}

// ---- 3d view ----

std::vector<render::DrawItem> Studio::OverlayItems() const {
  std::vector<render::DrawItem> items;
  const int box = renderer_->unit_box();
  const double z = 0.0015;
  if (grid_in_3d_) {
    const Eigen::Vector4f c = config_.Colour("grid");
    const Eigen::Vector2d lo = grid_.origin_xy_m, hi = grid_.MaxCorner();
    for (int i = 0; i <= grid_.nx; ++i) {
      const double x = lo.x() + i * grid_.cell_m.x();
      items.push_back(Segment(box, {x, lo.y(), z}, {x, hi.y(), z}, 0.0012, 0.001, c));
    }
    for (int j = 0; j <= grid_.ny; ++j) {
      const double y = lo.y() + j * grid_.cell_m.y();
      items.push_back(Segment(box, {lo.x(), y, z}, {hi.x(), y, z}, 0.0012, 0.001, c));
    }
  }
  auto tile = [&](const Eigen::Vector2i& cell, const Eigen::Vector4f& c) {
    render::DrawItem t;
    t.mesh = box;
    const Eigen::Vector2d p = grid_.CellCentre(cell.x(), cell.y());
    t.X_WM.translation() = Eigen::Vector3d(p.x(), p.y(), z + 0.001);
    t.scale_M = Eigen::Vector3f(static_cast<float>(grid_.cell_m.x()), static_cast<float>(grid_.cell_m.y()), 0.002f);
    t.rgba = c;
    items.push_back(t);
  };
  if (push_start_) tile(*push_start_, config_.Colour("start_cell"));
  if (push_end_) tile(*push_end_, config_.Colour("end_cell"));
  if (push_start_ && push_end_ && *push_start_ != *push_end_) {
    // the arrow floats above the blocks so it is never hidden
    const Eigen::Vector4f c = config_.Colour("arrow");
    const double h = grid_.push_height_m + 0.04;
    const Eigen::Vector2d a2 = grid_.CellCentre(push_start_->x(), push_start_->y());
    const Eigen::Vector2d b2 = grid_.CellCentre(push_end_->x(), push_end_->y());
    const Eigen::Vector3d a(a2.x(), a2.y(), h), b(b2.x(), b2.y(), h);
    const Eigen::Vector3d d = (b - a).normalized();
    const Eigen::Vector3d side(-d.y(), d.x(), 0.0);
    const double head = std::min(0.025, 0.5 * (b - a).norm());
    items.push_back(Segment(box, a, b - 0.5 * head * d, 0.006, 0.006, c));
    items.push_back(Segment(box, b, b - head * d + 0.6 * head * side, 0.006, 0.006, c));
    items.push_back(Segment(box, b, b - head * d - 0.6 * head * side, 0.006, 0.006, c));
  }
  // the selected plan action's grasp and placed pose as small axis triads
  if (plan_action_ >= 0 && plan_action_ < static_cast<int>(plan_.actions.size())) {
    const PlanAction& act = plan_.actions[plan_action_];
    auto triad = [&](const Eigen::Isometry3d& X) {
      const Eigen::Vector4f rgb[3] = {{0.9f, 0.2f, 0.2f, 1}, {0.2f, 0.9f, 0.2f, 1}, {0.2f, 0.3f, 0.95f, 1}};
      for (int k = 0; k < 3; ++k) {
        render::DrawItem t;
        t.mesh = box;
        const Eigen::Vector3d axis = X.linear().col(k);
        t.X_WM = X;
        t.X_WM.translation() = X.translation() + 0.03 * axis;
        Eigen::Vector3f s(0.006f, 0.006f, 0.006f);
        s[k] = 0.06f;
        t.scale_M = s;
        t.rgba = rgb[k];
        items.push_back(t);
      }
    };
    if (act.has_grasp) triad(act.X_WG);
    if (act.has_pose) triad(act.X_WO);
  }
  return items;
}

std::vector<double> Studio::ViewSignature(int width_px, int height_px) const {
  std::vector<double> v = {static_cast<double>(width_px), static_cast<double>(height_px), orbit_.target_m.x(),
                           orbit_.target_m.y(), orbit_.target_m.z(), orbit_.yaw_rad, orbit_.pitch_rad,
                           orbit_.distance_m, orbit_.fov_y_rad, static_cast<double>(scene_version_),
                           static_cast<double>(plan_.actions.size()), static_cast<double>(plan_step_),
                           static_cast<double>(plan_action_), grid_in_3d_ ? 1.0 : 0.0};
  for (const auto& c : {push_start_, push_end_}) {
    v.push_back(c ? c->x() : -1.0);
    v.push_back(c ? c->y() : -1.0);
  }
  for (char ch : selected_) v.push_back(ch);
  return v;
}

void Studio::RenderView(int width_px, int height_px) {
  if (!view_target_ || view_target_->width_px() != width_px || view_target_->height_px() != height_px) {
    view_target_.reset();
    view_target_ = std::make_unique<ColorTarget>(width_px, height_px);
    last_view_signature_.clear();
  }
  // the texture keeps the last render while nothing it shows changed
  std::vector<double> signature = ViewSignature(width_px, height_px);
  if (signature == last_view_signature_) return;
  last_view_signature_ = std::move(signature);
  ++view_renders_;
  render::SceneDrawOptions options;
  options.robot = &robot_.tree;
  options.robot_q = DisplayedRobotPositions();
  render::SceneDrawList list =
      render::BuildSceneDrawList(*renderer_, DisplayedScene(), options, PaletteFrom(config_));
  if (!selected_.empty()) {
    const std::uint32_t id = list.IdOf(selected_);
    for (auto& item : list.items) {
      if (id != render::kNoBody && item.body_id == id) item.rgba = config_.Colour("selected");
    }
  }
  for (auto& item : OverlayItems()) list.items.push_back(item);
  last_view_camera_ = orbit_.ToCamera(width_px, height_px);
  // keep imgui's framebuffer binding: the headless driver draws the ui into its own fbo
  GLint previous_fbo = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous_fbo);
  GLint previous_viewport[4];
  glGetIntegerv(GL_VIEWPORT, previous_viewport);
  view_target_->BindAndClear(config_.Colour("background"));
  glEnable(GL_DEPTH_TEST);
  renderer_->Draw(list.items, last_view_camera_);
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous_fbo));
  glViewport(previous_viewport[0], previous_viewport[1], previous_viewport[2], previous_viewport[3]);
}

void Studio::DrawViewport() {
  Place("viewport");
  ImGui::Begin("3D view", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::Checkbox("grid in 3D", &grid_in_3d_);
  Record("viewport.grid");
  ImGui::SameLine();
  if (ImGui::Button("Home")) orbit_ = OrbitCamera::FromDefaults(config_.view);
  Record("viewport.home");
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::SetTooltip("left drag: orbit\nright or middle drag: pan\nwheel: zoom\nclick: select a block\n"
                      "shift+click: push start / end cell");
  }
  const float line = ImGui::GetTextLineHeightWithSpacing();
  ImVec2 size = ImGui::GetContentRegionAvail();
  size.y -= line;
  size.x = std::max(size.x, 16.0f);
  size.y = std::max(size.y, 16.0f);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##view", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  Record("viewport.image");
  const ImGuiIO& io = ImGui::GetIO();
  const double rad_per_px = config_.view.orbit_deg_per_px * 3.14159265358979 / 180.0;
  if (ImGui::IsItemActive()) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f)) orbit_.Orbit(io.MouseDelta.x, io.MouseDelta.y, rad_per_px);
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 2.0f) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 2.0f)) {
      orbit_.Pan(io.MouseDelta.x, io.MouseDelta.y, config_.view.pan_m_per_px);
    }
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) orbit_.Zoom(std::pow(config_.view.zoom_per_wheel, io.MouseWheel));
  // a click without a drag picks what is under the mouse
  if (ImGui::IsItemDeactivated() && ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    const ImVec2 d(io.MousePos.x - io.MouseClickedPos[0].x, io.MousePos.y - io.MouseClickedPos[0].y);
    if (d.x * d.x + d.y * d.y < 9.0f && last_view_camera_.width_px == static_cast<int>(size.x)) {
      Eigen::Vector3d origin, direction;
      last_view_camera_.PixelRay(io.MousePos.x - p0.x - 0.5, io.MousePos.y - p0.y - 0.5, &origin, &direction);
      if (io.KeyShift) {
        // shift+click: the push-grid cell where the ray meets the floor
        if (direction.z() < -1e-9) {
          const Eigen::Vector3d p = origin - (origin.z() / direction.z()) * direction;
          int cx = 0, cy = 0;
          if (grid_.CellOf(p.head<2>(), &cx, &cy)) {
            ClickCell(cx, cy);
          } else {
            log_.Warning("shift+click: no push-grid cell there");
          }
        }
      } else {
        const auto hit = PickBox(scene_, origin, direction);
        Select(hit ? hit->body : "");
      }
    }
  }
  RenderView(static_cast<int>(size.x), static_cast<int>(size.y));
  // gl textures run bottom-up
  ImGui::GetWindowDrawList()->AddImage(view_target_->imgui_id(), p0, ImVec2(p0.x + size.x, p0.y + size.y),
                                       ImVec2(0, 1), ImVec2(1, 0));
  const scene::Box* box = selected_.empty() ? nullptr : scene_.FindBlock(selected_);
  if (!box) {
    for (const auto& w : scene_.walls) if (w.name == selected_) box = &w;
    if (!selected_.empty() && scene_.plate.name == selected_) box = &scene_.plate;
  }
  if (box) {
    ImGui::Text("%s: %s", box->name.c_str(), FormatPose(*box).c_str());
  } else {
    ImGui::TextDisabled("nothing selected");
  }
  ImGui::End();
}

// ---- observation ----

void Studio::DrawGridOverlay(const ImageOnScreen& image, bool cells) const {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 c = ToImColour(config_.Colour("grid"));
  const Eigen::Vector2d lo = grid_.origin_xy_m, hi = grid_.MaxCorner();
  for (int i = 0; i <= grid_.nx; ++i) {
    const double x = lo.x() + i * grid_.cell_m.x();
    const Eigen::Vector2f a = image.ToScreen({x, lo.y()}), b = image.ToScreen({x, hi.y()});
    dl->AddLine(ImVec2(a.x(), a.y()), ImVec2(b.x(), b.y()), c, 1.0f);
  }
  for (int j = 0; j <= grid_.ny; ++j) {
    const double y = lo.y() + j * grid_.cell_m.y();
    const Eigen::Vector2f a = image.ToScreen({lo.x(), y}), b = image.ToScreen({hi.x(), y});
    dl->AddLine(ImVec2(a.x(), a.y()), ImVec2(b.x(), b.y()), c, 1.0f);
  }
  if (!cells) return;
  auto fill = [&](const Eigen::Vector2i& cell, const Eigen::Vector4f& colour) {
    const Eigen::Vector2f a = image.ToScreen(grid_.CellMin(cell.x(), cell.y()));
    const Eigen::Vector2f b = image.ToScreen(grid_.CellMax(cell.x(), cell.y()));
    dl->AddRectFilled(ImVec2(std::min(a.x(), b.x()), std::min(a.y(), b.y())),
                      ImVec2(std::max(a.x(), b.x()), std::max(a.y(), b.y())), ToImColour(colour));
  };
  if (hovered_cell_) fill(*hovered_cell_, Eigen::Vector4f(1, 1, 1, 0.35f));
  if (push_start_) fill(*push_start_, config_.Colour("start_cell"));
  if (push_end_) fill(*push_end_, config_.Colour("end_cell"));
  if (push_start_ && push_end_) DrawPushArrow(image, *push_start_, *push_end_);
}

void Studio::DrawPushArrow(const ImageOnScreen& image, const Eigen::Vector2i& start, const Eigen::Vector2i& end) const {
  if (start == end) return;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 c = ToImColour(config_.Colour("arrow"));
  const Eigen::Vector2f a = image.ToScreen(grid_.CellCentre(start.x(), start.y()));
  const Eigen::Vector2f b = image.ToScreen(grid_.CellCentre(end.x(), end.y()));
  const Eigen::Vector2f d = (b - a).normalized();
  const Eigen::Vector2f n(-d.y(), d.x());
  const float head = std::min(14.0f, 0.6f * (b - a).norm());
  const Eigen::Vector2f base = b - head * d;
  dl->AddLine(ImVec2(a.x(), a.y()), ImVec2(base.x(), base.y()), c, 3.0f);
  const Eigen::Vector2f l = base + 0.5f * head * n, r = base - 0.5f * head * n;
  dl->AddTriangleFilled(ImVec2(b.x(), b.y()), ImVec2(l.x(), l.y()), ImVec2(r.x(), r.y()), c);
}

void Studio::DrawObservationImage(const char* id, const Texture& texture, const cv::Mat& image,
                                  const perception::GridSpec& grid, float width_px, bool grid_overlay) {
  const double ex = grid.max_xy_m.x() - grid.min_xy_m.x(), ey = grid.max_xy_m.y() - grid.min_xy_m.y();
  const float w = width_px, h = width_px * static_cast<float>(ex / ey);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  if (texture.empty()) {
    ImGui::Dummy(ImVec2(w, h));
    return;
  }
  ImGui::Image(texture.imgui_id(), ImVec2(w, h));
  Record(id);
  ImageOnScreen on{p0.x, p0.y, w, h, grid.min_xy_m, grid.max_xy_m};
  if (grid_overlay) DrawGridOverlay(on, false);
  if (ImGui::IsItemHovered()) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int col = std::clamp(static_cast<int>((m.x - p0.x) / w * image.cols), 0, image.cols - 1);
    const int row = std::clamp(static_cast<int>((m.y - p0.y) / h * image.rows), 0, image.rows - 1);
    const Eigen::Vector2d xy = grid.CellCentre(row, col);
    hovered_pixel_ = HoveredPixel{std::string(id).substr(std::string(id).find('.') + 1), row, col,
                                  static_cast<int>(image.at<unsigned char>(row, col)), xy};
    ImGui::BeginTooltip();
    ImGui::Text("pixel (row %d, col %d) = %d", row, col, static_cast<int>(image.at<unsigned char>(row, col)));
    ImGui::Text("world x %.3f, y %.3f m", xy.x(), xy.y());
    ImGui::EndTooltip();
  }
}

void Studio::DrawObservationPanel() {
  hovered_pixel_.reset();
  Place("observation");
  ImGui::Begin("Observation", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::SetNextItemWidth(120);
  ImGui::SliderFloat("zoom", &zoom_, config_.zoom_min, config_.zoom_max, "%.1fx");
  Record("observation.zoom");
  ImGui::SameLine();
  ImGui::Checkbox("push grid", &grid_on_observation_);
  Record("observation.grid");
  const float avail = ImGui::GetContentRegionAvail().x;
  // two images side by side at zoom 1, leaving room for a scrollbar
  const float width = std::floor(0.5f * (avail - 2.0f * ImGui::GetStyle().ItemSpacing.x - 14.0f) * zoom_);
  ImGui::BeginChild("##obs", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
  ImGui::BeginGroup();
  ImGui::Text("objects %d x %d (%d set)", observation_.objects.rows, observation_.objects.cols,
              observation_.objects.empty() ? 0 : cv::countNonZero(observation_.objects));
  DrawObservationImage("observation.objects", objects_texture_, observation_.objects, observation_.object_grid, width,
                       grid_on_observation_);
  ImGui::EndGroup();
  ImGui::SameLine();
  ImGui::BeginGroup();
  ImGui::Text("bin %d x %d (%d set)", observation_.bin.rows, observation_.bin.cols,
              observation_.bin.empty() ? 0 : cv::countNonZero(observation_.bin));
  DrawObservationImage("observation.bin", bin_texture_, observation_.bin, observation_.bin_grid, width,
                       grid_on_observation_);
  ImGui::EndGroup();
  ImGui::EndChild();
  ImGui::End();
}

// ---- push grid ----

void Studio::DrawPushPanel() {
  Place("push");
  ImGui::Begin("Push grid", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const bool available = push_backend_->available();
  if (available) {
    ImGui::TextWrapped("%s", push_backend_->status().c_str());
  } else {
    ImGui::PushStyleColor(ImGuiCol_Text, ToImVec4(config_.Colour("invalid")));
    ImGui::TextWrapped("%s", push_backend_->status().c_str());
    ImGui::PopStyleColor();
  }
  // the grid over the object image, sized to the panel; click start then end
  const perception::GridSpec& g = observation_.object_grid;
  const double ex = g.max_xy_m.x() - g.min_xy_m.x(), ey = g.max_xy_m.y() - g.min_xy_m.y();
  // room below the grid for the cells, buttons, three flags and the before / after images
  const float avail = ImGui::GetContentRegionAvail().x;
  const float thumb_w = std::floor((avail - 3 * ImGui::GetStyle().ItemSpacing.x) / 4);
  const float line = ImGui::GetTextLineHeightWithSpacing(), frame = ImGui::GetFrameHeightWithSpacing();
  const float below = 7 * line + 2 * frame + 0.8f * thumb_w;
  const float max_h = std::max(ImGui::GetContentRegionAvail().y - below, 60.0f);
  const float w = std::floor(std::min(avail, max_h * static_cast<float>(ey / ex)));
  const float h = std::floor(w * static_cast<float>(ex / ey));
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##grid", ImVec2(std::max(w, 1.0f), std::max(h, 1.0f)));
  Record("push.grid");
  push_image_ = ImageOnScreen{p0.x, p0.y, w, h, g.min_xy_m, g.max_xy_m};
  hovered_cell_.reset();
  const ImVec2 m = ImGui::GetIO().MousePos;
  int ix = 0, iy = 0;
  const bool on_cell = push_image_.Inside(m.x, m.y) && grid_.CellOf(push_image_.ToWorld(m.x, m.y), &ix, &iy);
  if (ImGui::IsItemHovered() && on_cell) hovered_cell_ = Eigen::Vector2i(ix, iy);
  if (ImGui::IsItemClicked(ImGuiMouseButton_Left) && on_cell) ClickCell(ix, iy);
  if (!objects_texture_.empty()) {
    ImGui::GetWindowDrawList()->AddImage(objects_texture_.imgui_id(), p0, ImVec2(p0.x + w, p0.y + h));
  }
  DrawGridOverlay(push_image_, true);
  if (hovered_cell_) {
    ImGui::BeginTooltip();
    ImGui::Text("cell (%d, %d): x %.3f, y %.3f m", ix, iy, grid_.CellCentre(ix, iy).x(), grid_.CellCentre(ix, iy).y());
    ImGui::EndTooltip();
  }
  auto cell_text = [](const std::optional<Eigen::Vector2i>& c) {
    return c ? "(" + std::to_string(c->x()) + ", " + std::to_string(c->y()) + ")" : std::string("-");
  };
  ImGui::Text("start %s  end %s", cell_text(push_start_).c_str(), cell_text(push_end_).c_str());
  const bool can_execute = available && push_start_ && push_end_;
  ImGui::BeginDisabled(!can_execute);
  if (ImGui::Button("Execute")) ExecutePush();
  ImGui::EndDisabled();
  Record("push.execute", can_execute);
  ImGui::SameLine();
  ImGui::BeginDisabled(history_.empty());
  if (ImGui::Button("Undo")) UndoPush();
  ImGui::EndDisabled();
  Record("push.undo", !history_.empty());
  ImGui::SameLine();
  if (ImGui::Button("Clear")) ClearCells();
  Record("push.clear");
  if (last_push_) {
    const PushOutcome& o = *last_push_;
    auto flag = [&](const char* name, const PushFlag& f) {
      ImGui::PushStyleColor(ImGuiCol_Text, ToImVec4(config_.Colour(f.ok ? "valid" : "invalid")));
      ImGui::Text("%s %s", name, f.ok ? "yes" : "no ");
      ImGui::PopStyleColor();
      ImGui::SameLine();
      ImGui::TextWrapped("%s", f.reason.c_str());
    };
    ImGui::Text("last push (%d,%d)->(%d,%d): %s", o.cells.sx, o.cells.sy, o.cells.ex, o.cells.ey,
                o.valid ? "VALID" : "INVALID");
    flag("Valid_i", o.valid_i);
    flag("Valid_e", o.valid_e);
    flag("Valid_c", o.valid_c);
    // in world proportions: the object image spans the bin interior, the bin image its outside
    auto aspect = [](const perception::GridSpec& grid) {
      return static_cast<float>((grid.max_xy_m.x() - grid.min_xy_m.x()) / (grid.max_xy_m.y() - grid.min_xy_m.y()));
    };
    const float aspects[4] = {aspect(observation_.object_grid), aspect(observation_.object_grid),
                              aspect(observation_.bin_grid), aspect(observation_.bin_grid)};
    const Texture* t[4] = {&before_objects_, &after_objects_, &before_bin_, &after_bin_};
    const char* labels[4] = {"obj before", "obj after", "bin before", "bin after"};
    for (int k = 0; k < 4; ++k) {
      if (k) ImGui::SameLine();
      ImGui::BeginGroup();
      ImGui::TextUnformatted(labels[k]);
      const ImVec2 size(thumb_w, std::floor(thumb_w * aspects[k]));
      if (!t[k]->empty()) {
        ImGui::Image(t[k]->imgui_id(), size);
      } else {
        ImGui::Dummy(size);
      }
      ImGui::EndGroup();
    }
  } else {
    ImGui::TextDisabled("no push executed yet");
  }
  ImGui::End();
}

// ---- plan ----

void Studio::DrawPlanPanel() {
  Place("plan");
  ImGui::Begin("Plan", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const bool available = plan_backend_->available();
  ImGui::PushStyleColor(ImGuiCol_Text, ToImVec4(config_.Colour(available ? "valid" : "invalid")));
  ImGui::TextWrapped("%s", plan_backend_->status().c_str());
  ImGui::PopStyleColor();
  if (solving_) {
    if (ImGui::Button("Cancel")) CancelSolve();
    Record("plan.cancel");
    ImGui::SameLine();
    ImGui::Text("solving %.1f s", WallClockS() - solve_started_s_);
    ImGui::TextWrapped("%s", plan_backend_->Progress().c_str());
  } else {
    ImGui::BeginDisabled(!available);
    if (ImGui::Button("Solve")) SolvePlan();
    ImGui::EndDisabled();
    Record("plan.solve", available);
  }
  const int total = TotalSteps(plan_);
  const bool has_trajectory = total > 0;
  ImGui::SameLine();
  ImGui::BeginDisabled(!has_trajectory);
  if (ImGui::Button(playing_ ? "Pause" : "Play")) TogglePlay();
  Record("plan.play", has_trajectory);
  ImGui::SameLine();
  if (ImGui::Button("<")) StepPlan(-1);
  Record("plan.prev", has_trajectory);
  ImGui::SameLine();
  if (ImGui::Button(">")) StepPlan(+1);
  Record("plan.step", has_trajectory);
  int step = plan_step_;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderInt("##step", &step, 0, std::max(total - 1, 0), "step %d")) StepPlan(step - plan_step_);
  Record("plan.slider", has_trajectory);
  ImGui::EndDisabled();
  ImGui::Separator();
  if (plan_.actions.empty()) {
    ImGui::TextDisabled(solving_ ? "solving..." : available ? "no plan: press Solve" : "no plan: the solver is not available");
  }
  ImGui::BeginChild("##actions");
  for (int i = 0; i < static_cast<int>(plan_.actions.size()); ++i) {
    const PlanAction& a = plan_.actions[i];
    std::string label = std::to_string(i + 1) + ". " + a.name + "(";
    for (size_t k = 0; k < a.arguments.size(); ++k) label += (k ? ", " : "") + a.arguments[k];
    label += ")##" + std::to_string(i);
    if (ImGui::Selectable(label.c_str(), plan_action_ == i)) {
      plan_action_ = i;
      // jump to the action's first trajectory step
      int first = 0;
      for (int k = 0; k < i; ++k) first += static_cast<int>(plan_.actions[k].trajectory.size());
      if (total > 0) plan_step_ = std::min(first, total - 1);
    }
    Record("plan.action." + std::to_string(i));
  }
  ImGui::EndChild();
  ImGui::End();
}

// ---- log ----

void Studio::DrawLogPanel() {
  Place("log");
  ImGui::Begin("Log", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (ImGui::Button("Clear")) log_.Clear();
  Record("log.clear");
  ImGui::SameLine();
  ImGui::TextDisabled("%d errors so far", log_.num_errors());
  ImGui::BeginChild("##lines", ImVec2(0, 0), true, ImGuiWindowFlags_HorizontalScrollbar);
  for (const auto& line : log_.lines()) {
    const bool colour = line.level != Log::Level::kInfo;
    if (colour) {
      ImGui::PushStyleColor(ImGuiCol_Text, line.level == Log::Level::kError ? ToImVec4(config_.Colour("invalid"))
                                                                          : ImVec4(0.95f, 0.75f, 0.25f, 1.0f));
    }
    ImGui::Text("%7.2f %-5s %s", line.time_s, LevelName(line.level), line.text.c_str());
    if (colour) ImGui::PopStyleColor();
  }
  if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 1.0f) ImGui::SetScrollHereY(1.0f);
  ImGui::EndChild();
  ImGui::End();
}

}  // namespace pushtamp::ui
