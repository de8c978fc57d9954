// the teleoperation panel: jog each joint (sliders, buttons, keys), jog the tool in cartesian space
// through ik (top-down translation and yaw), open / close the gripper, grasp and release a cube, a
// manual push dragged from start to end cell; a glfw gamepad jogs too. the arm moves in its own
// bullet world (engine/teleop) and the studio's scene follows it. records the session to a ros bag
// (engine/record; pushtamp-studio --record FILE.bag starts recording at once) and plays a
// recording back, saying whether every snapshot was reproduced.
// a manual push runs as a background job ("teleop") against the teleop world (ui/panels/teleop_world.h):
// frames go on, the panel says what runs (and can cancel it), further teleop input is refused
// until its result is applied. jogs, the gripper, grasp and release take a few milliseconds
// (docs/studio.md) and run at once on the ui thread, between jobs. playback runs each recorded
// action as a job of its own.
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "engine/common/error.h"
#include "engine/push/push_executor.h"
#include "engine/record/recorder.h"
#include "engine/record/replay.h"
#include "ui/gamepad.h"
#include "ui/panel.h"
#include "ui/panels/image_overlay.h"
#include "ui/panels/teleop_world.h"

namespace pushtamp::ui {

namespace {

constexpr const char* kJob = "teleop";

// "push (3,10)->(10,10)", "jog_tool", ...
std::string Describe(const nlohmann::json& action) {
  const std::string type = action.value("type", std::string("action"));
  if (type != "push" || !action.contains("cells")) return type;
  const nlohmann::json& c = action["cells"];
  return "push (" + c[0].dump() + "," + c[1].dump() + ")->(" + c[2].dump() + "," + c[3].dump() + ")";
}

class TeleopPanel : public Panel {
 public:
  const char* title() const override { return "Teleop"; }
  // a tab beside the plan (the push slot's grid has a golden image of its own size)
  const char* slot() const override { return "plan"; }

  ~TeleopPanel() override {
    // what was recorded stays: the bag is closed (FILE.active -> FILE)
    StopRecording(nullptr);
  }

  // every frame, drawn or not (another tab may be in front)
  void HandleKeys(StudioState& s, JobQueue& jobs) override {
    // the teleop world is the job's while one is in flight
    if (!jobs.busy(kJob)) {
      if (!s.record_path.empty() && !started_from_flag_) {
        // pushtamp-studio --record: teleoperation and recording from the first frame, until the
        // path is cleared
        started_from_flag_ = true;
        Start(s);
        std::snprintf(path_, sizeof(path_), "%s", s.record_path.c_str());
        StartRecording(s);
      }
      if (started_from_flag_ && s.record_path.empty() && recording()) StopRecording(&s);
      if (active()) Follow(s);
      Refresh(jobs);
    }
    if (active()) ApplyGamepad(s, jobs);
    if (!active() || ImGui::GetIO().WantTextInput) return;
    for (int j = 0; j < 7; ++j) {
      if (ImGui::IsKeyPressed('1' + j, false)) joint_ = j;
    }
    if (ImGui::IsKeyPressed('=', true)) Do(s, jobs, record::JogJointAction(joint_, JointStep()));
    if (ImGui::IsKeyPressed('-', true)) Do(s, jobs, record::JogJointAction(joint_, -JointStep()));
    const double d = step_mm_ / 1000.0, yaw = step_deg_ * M_PI / 180.0;
    const struct {
      int key;
      Eigen::Vector3d dp;
      double dyaw;
    } moves[] = {{'I', {d, 0, 0}, 0}, {'K', {-d, 0, 0}, 0}, {'J', {0, d, 0}, 0}, {'L', {0, -d, 0}, 0},
                 {'U', {0, 0, d}, 0}, {'O', {0, 0, -d}, 0}, {'N', {0, 0, 0}, yaw}, {'M', {0, 0, 0}, -yaw}};
    for (const auto& m : moves) {
      if (ImGui::IsKeyPressed(m.key, true)) Do(s, jobs, record::JogToolAction(m.dp, m.dyaw));
    }
    if (ImGui::IsKeyPressed('G', false)) Do(s, jobs, record::GraspAction());
    if (ImGui::IsKeyPressed('B', false)) Do(s, jobs, record::ReleaseAction());
  }

  void Draw(StudioState& s, JobQueue& jobs) override {
    if (playing()) {
      DrawPlayback(s, jobs);
      return;
    }
    if (!active()) {
      ImGui::TextWrapped("Jog the arm in bullet from the current scene; cubes react to it.");
      if (ImGui::Button("Start teleoperation")) Start(s);
      RecordWidget(s, "teleop.start");
      DrawRecordingControls(s, false);
      return;
    }
    Refresh(jobs);
    const bool busy = jobs.busy(kJob);
    DrawJob(s, jobs, busy);
    if (s.gamepad) ImGui::Text("gamepad: %s (sticks jog the tool, triggers joint %d)", s.gamepad->name.c_str(), joint_ + 1);
    // while a job runs every control is disabled: the view is the one taken before it
    ImGui::BeginDisabled(busy);
    DrawJoints(s, jobs, busy);
    DrawTool(s, jobs, busy);
    DrawGripper(s, jobs, busy);
    DrawPushGrid(s, jobs, busy);
    DrawRecordingControls(s, busy);
    if (ImGui::Button("Stop teleoperation")) {
      StopRecording(&s);
      world_.reset();
    }
    RecordWidget(s, "teleop.stop", !busy);
    ImGui::EndDisabled();
  }

 private:
  double JointStep() const { return joint_step_deg_ * M_PI / 180.0; }
  bool active() const { return world_ && world_->teleop; }
  bool recording() const { return world_ && world_->recorder; }
  bool playing() const { return play_world_ != nullptr; }

  // the view the panel draws, taken from the teleop world whenever no job uses it
  void Refresh(const JobQueue& jobs) {
    if (active() && !jobs.busy(kJob)) view_ = ViewOf(*world_->teleop, world_->recorder.get());
  }

  // pushes (manual ones and played back ones) run only in teleop jobs, through the default push
  // executor on the job's own gl (CurrentTeleopJobGl)
  void MakeContext(StudioState&) {
    if (context_.pusher) return;
    context_.motion = motion::DefaultMotionConfig();
    context_.pusher = []() -> push::PushExecutor& {
      TeleopWorkerGl* gl = CurrentTeleopJobGl();
      if (!gl) throw Error("teleop: internal: a push outside a teleop job");
      return gl->executor();
    };
  }

  void Start(StudioState& s) {
    teleop::Snapshot start{s.scene, s.robot_q, std::nullopt, 0.0};
    world_ = std::make_shared<TeleopWorld>(s.robot, s.observer->config());
    world_->teleop = std::make_unique<teleop::Teleop>(s.robot, start);
    MakeContext(s);
    scene_version_ = s.scene_version;
    history_size_ = s.history.size();
    view_ = ViewOf(*world_->teleop, nullptr);
    s.log.Info("teleop: started from the current scene");
  }

  // a change of the scene made elsewhere (the push panel, a new scene): the teleop world follows,
  // and a recording notes it (a push as a push action, anything else as a new state). between jobs.
  void Follow(StudioState& s) {
    if (s.scene_version == scene_version_) return;
    const teleop::Snapshot now{s.scene, s.robot_q, std::nullopt, world_->teleop->time_s()};
    if (world_->recorder) {
      // a push adds to the history; an undo or a new scene does not. a push made while a teleop
      // job ran started from a scene the teleop world has left: a new state too
      if (s.history.size() > history_size_ && s.last_push && !follow_as_state_) {
        const PushCells& c = s.last_push->cells;
        nlohmann::json a = record::PushAction({c.sx, c.sy, c.ex, c.ey});
        a["by"] = "studio";
        world_->recorder->RecordOutcome(a, {s.last_push->valid_i.ok, s.last_push->valid_i.reason, 0}, now);
      } else {
        world_->recorder->RecordOutcome(record::SetStateAction(now), {true, "", 0}, now);
      }
    } else {
      world_->teleop->Reset(now);
    }
    follow_as_state_ = false;
    scene_version_ = s.scene_version;
    history_size_ = s.history.size();
  }

  // one action through the recorder (when recording), the studio's scene and robot updated: a
  // push as a background job, the rest at once; refused while a job is in flight
  void Do(StudioState& s, JobQueue& jobs, const nlohmann::json& action) {
    if (!active()) return;
    if (jobs.busy(kJob)) {
      Refuse(s, Describe(action));
      return;
    }
    if (action.value("type", std::string()) == "push") {
      Submit(s, jobs, action);
      return;
    }
    try {
      const teleop::MoveResult r = world_->recorder ? world_->recorder->Apply(action)
                                                    : record::Apply(*world_->teleop, action, "teleop panel", context_);
      if (!r.ok) s.log.Warning("teleop " + action.value("type", std::string()) + ": " + r.reason);
      s.robot_q = world_->teleop->q();
      s.SetScene(world_->teleop->Scene(), "teleop " + action.dump(), false);
      scene_version_ = s.scene_version;
      history_size_ = s.history.size();
    } catch (const std::exception& e) {
      s.log.Error(std::string("teleop: ") + e.what());
    }
    Refresh(jobs);
  }

  // once per job, so held keys and sticks do not flood the log
  void Refuse(StudioState& s, const std::string& what) {
    if (!refused_) s.log.Warning("teleop: " + what + " refused: " + in_flight_ + " is still running");
    refused_ = true;
  }

  // the action on a worker against the teleop world; the result is applied at the start of the
  // frame after it finished (Finish)
  void Submit(StudioState& s, JobQueue& jobs, const nlohmann::json& action) {
    const std::shared_ptr<TeleopWorld> world = world_;
    record::ActionContext* context = &context_;
    in_flight_ = Describe(action);
    refused_ = false;
    cancelling_ = false;
    s.log.Info("teleop: " + in_flight_ + " in the background");
    // the panel outlives the queue's jobs (the studio shuts the queue down first)
    jobs.Submit(kJob, [this, world, context, action](const CancelFlag& cancel) -> JobQueue::Apply {
      auto r = std::make_shared<const TeleopJobResult>(RunTeleopJob(*world, action, *context, cancel));
      return [this, world, action, r](StudioState& st) { Finish(st, *world, action, *r); };
    });
  }

  void Finish(StudioState& s, const TeleopWorld& world, const nlohmann::json& action, const TeleopJobResult& r) {
    if (&world != world_.get()) return;  // stopped meanwhile (the controls are disabled: not expected)
    view_ = r.view;
    const std::string what = Describe(action);
    const bool cancelling = cancelling_;
    cancelling_ = false;
    if (!r.error.empty()) {
      s.log.Error("teleop: " + r.error);
      return;
    }
    if (r.cancelled) {
      s.log.Info("teleop: " + what + " cancelled: the teleop world is back where it was" +
                 (world.recorder ? " (recorded as a set_state)" : ""));
      return;
    }
    if (cancelling) s.log.Info("teleop: the cancel came after " + what + " had ended: it stays");
    if (!r.move.ok) s.log.Warning("teleop " + action.value("type", std::string()) + ": " + r.move.reason);
    if (s.scene_version != scene_version_) {
      // the scene changed elsewhere while it ran: the studio's scene stays, the teleop world
      // follows it in the next frame
      s.log.Warning("teleop: " + what + " finished after the scene changed elsewhere; the teleop world follows the scene");
      follow_as_state_ = true;
      return;
    }
    s.robot_q = r.q;
    s.SetScene(r.scene, "teleop " + action.dump(), false);
    scene_version_ = s.scene_version;
    history_size_ = s.history.size();
  }

  // what runs, and its cancel
  void DrawJob(StudioState& s, JobQueue& jobs, bool busy) {
    if (!busy) return;
    ImGui::TextWrapped("%s running in the background%s; teleop input is refused until it finishes", in_flight_.c_str(),
                       cancelling_ ? " (cancelled: it is undone when it ends)" : "");
    RecordWidget(s, "teleop.running");
    ImGui::BeginDisabled(cancelling_);
    if (ImGui::Button("Cancel##teleop")) {
      jobs.Cancel(kJob);
      cancelling_ = true;
    }
    ImGui::EndDisabled();
    RecordWidget(s, "teleop.cancel", !cancelling_);
  }

  void DrawJoints(StudioState& s, JobQueue& jobs, bool busy) {
    ImGui::SetNextItemWidth(100);
    ImGui::SliderFloat("deg: joint step (keys 1-7, -/=)", &joint_step_deg_, 0.1f, 10.0f, "%.1f");
    const Eigen::VectorXd q = view_.q_arm;
    for (int j = 0; j < 7; ++j) {
      const robot::Joint& joint = s.robot.tree.position_joint(s.robot.arm[j]);
      ImGui::PushID(j);
      if (ImGui::SmallButton("-")) Do(s, jobs, record::JogJointAction(j, -JointStep()));
      RecordWidget(s, "teleop.joint" + std::to_string(j + 1) + ".minus", !busy);
      ImGui::SameLine();
      if (ImGui::SmallButton("+")) Do(s, jobs, record::JogJointAction(j, JointStep()));
      RecordWidget(s, "teleop.joint" + std::to_string(j + 1) + ".plus", !busy);
      ImGui::SameLine();
      float v = static_cast<float>(q[j]);
      ImGui::SetNextItemWidth(-1);
      const std::string label = (j == joint_ ? "> " : "  ") + std::string("j") + std::to_string(j + 1);
      if (ImGui::SliderFloat(label.c_str(), &v, static_cast<float>(joint.lower), static_cast<float>(joint.upper), "%.3f rad")) {
        pending_joint_ = j;
        pending_value_ = v;
      }
      // the slider's move is applied once released, as one jog
      if (ImGui::IsItemDeactivatedAfterEdit() && pending_joint_ == j) {
        Do(s, jobs, record::JogJointAction(j, pending_value_ - q[j]));
        pending_joint_ = -1;
      }
      RecordWidget(s, "teleop.joint" + std::to_string(j + 1), !busy);
      ImGui::PopID();
    }
  }

  void DrawTool(StudioState& s, JobQueue& jobs, bool busy) {
    const Eigen::Isometry3d X = view_.X_WT;
    const double yaw = std::atan2(X.linear()(1, 0), X.linear()(0, 0));
    ImGui::Text("tool (%.3f, %.3f, %.3f) m, yaw %.1f deg", X.translation().x(), X.translation().y(),
                X.translation().z(), yaw * 180.0 / M_PI);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("keys: I/K x, J/L y, U/O z, N/M yaw");
    ImGui::SetNextItemWidth(80);
    ImGui::SliderFloat("mm", &step_mm_, 1.0f, 50.0f, "%.0f");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    ImGui::SliderFloat("deg steps", &step_deg_, 1.0f, 45.0f, "%.0f");
    const double d = step_mm_ / 1000.0, r = step_deg_ * M_PI / 180.0;
    const struct {
      const char* label;
      const char* widget;
      Eigen::Vector3d dp;
      double dyaw;
    } buttons[] = {{"+x", "teleop.tool.x+", {d, 0, 0}, 0},  {"-x", "teleop.tool.x-", {-d, 0, 0}, 0},
                   {"+y", "teleop.tool.y+", {0, d, 0}, 0},  {"-y", "teleop.tool.y-", {0, -d, 0}, 0},
                   {"+z", "teleop.tool.z+", {0, 0, d}, 0},  {"-z", "teleop.tool.z-", {0, 0, -d}, 0},
                   {"+yaw", "teleop.tool.yaw+", {0, 0, 0}, r}, {"-yaw", "teleop.tool.yaw-", {0, 0, 0}, -r}};
    for (size_t k = 0; k < std::size(buttons); ++k) {
      if (k % 4) ImGui::SameLine();
      if (ImGui::Button(buttons[k].label)) Do(s, jobs, record::JogToolAction(buttons[k].dp, buttons[k].dyaw));
      RecordWidget(s, buttons[k].widget, !busy);
    }
  }

  void DrawGripper(StudioState& s, JobQueue& jobs, bool busy) {
    const auto& between = view_.between;
    const std::string what = view_.held ? "holding " + *view_.held
                             : between  ? *between + " between the fingers"
                                        : "nothing between the fingers";
    ImGui::Text("gripper %.1f mm each finger; %s", view_.finger_m * 1000.0, what.c_str());
    const bool held = view_.held.has_value();
    ImGui::BeginDisabled(held);
    if (ImGui::Button("Open")) Do(s, jobs, record::GripperAction(view_.open_finger_m));
    RecordWidget(s, "teleop.open", !busy && !held);
    ImGui::SameLine();
    if (ImGui::Button("Close")) Do(s, jobs, record::GripperAction(0.0));
    RecordWidget(s, "teleop.close", !busy && !held);
    ImGui::SameLine();
    ImGui::BeginDisabled(!between);
    if (ImGui::Button("Grasp (G)")) Do(s, jobs, record::GraspAction());
    RecordWidget(s, "teleop.grasp", !busy && !held && between);
    ImGui::EndDisabled();
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!held);
    if (ImGui::Button("Release (B)")) Do(s, jobs, record::ReleaseAction());
    RecordWidget(s, "teleop.release", !busy && held);
    ImGui::EndDisabled();
  }

  // drag from the start cell to the end cell over the object image: one manual push
  void DrawPushGrid(StudioState& s, JobQueue& jobs, bool busy) {
    const perception::GridSpec& g = s.observation.object_grid;
    const double ex = g.max_xy_m.x() - g.min_xy_m.x(), ey = g.max_xy_m.y() - g.min_xy_m.y();
    const float w = std::floor(std::min(ImGui::GetContentRegionAvail().x, 150.0f));
    const float h = std::floor(w * static_cast<float>(ex / ey));
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##teleop_grid", ImVec2(std::max(w, 1.0f), std::max(h, 1.0f)));
    RecordWidget(s, "teleop.grid", !busy && !view_.held);
    const ImageOnScreen image{p0.x, p0.y, w, h, g.min_xy_m, g.max_xy_m};
    const ImVec2 m = ImGui::GetIO().MousePos;
    int ix = 0, iy = 0;
    const bool on_cell = image.Inside(m.x, m.y) && s.grid.CellOf(image.ToWorld(m.x, m.y), &ix, &iy);
    if (ImGui::IsItemActivated() && on_cell) drag_start_ = Eigen::Vector2i(ix, iy);
    if (ImGui::IsItemDeactivated() && drag_start_) {
      if (on_cell && Eigen::Vector2i(ix, iy) != *drag_start_) {
        Do(s, jobs, record::PushAction({drag_start_->x(), drag_start_->y(), ix, iy}));
      }
      drag_start_.reset();
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("manual push: drag from the start cell to the end cell");
    ImDrawList* dl = ImGui::GetWindowDrawList();
    if (!s.objects_texture.empty()) dl->AddImage(s.objects_texture.imgui_id(), p0, ImVec2(p0.x + w, p0.y + h));
    DrawGridOverlay(s, image, false);
    if (drag_start_ && ImGui::IsItemActive()) {
      const Eigen::Vector2f a = image.ToScreen(s.grid.CellCentre(drag_start_->x(), drag_start_->y()));
      dl->AddLine(ImVec2(a.x(), a.y()), m, ToImColour(s.config.Colour("arrow")), 2.0f);
    }
  }

  // the gamepad the host polled this frame (StudioState::gamepad), mapped by MapGamepad
  // (ui/gamepad.h): a quarter of a step per frame at full deflection
  void ApplyGamepad(StudioState& s, JobQueue& jobs) {
    if (!s.gamepad) {
      pad_before_.reset();
      return;
    }
    GamepadSettings settings;
    settings.tool_step_m = step_mm_ / 1000.0 * 0.25;
    settings.yaw_step_rad = step_deg_ * M_PI / 180.0 * 0.25;
    settings.joint_step_rad = JointStep() * 0.25;
    // a pad that just appeared was at rest before
    const GamepadCommands c = MapGamepad(*s.gamepad, pad_before_ ? *pad_before_ : GamepadInput{}, joint_, settings);
    pad_before_ = *s.gamepad;
    joint_ = c.joint;
    // while a job runs what the pad asks for is refused (its presses are used up, not delayed)
    if (jobs.busy(kJob)) {
      if (c.tool_jog() || c.joint_delta_rad != 0.0 || c.open || c.close || c.grasp || c.release) Refuse(s, "gamepad input");
      return;
    }
    if (c.tool_jog()) Do(s, jobs, record::JogToolAction(c.dp_W, c.dyaw_rad));
    if (c.joint_delta_rad != 0.0) Do(s, jobs, record::JogJointAction(c.joint, c.joint_delta_rad));
    if (c.open && !view_.held) Do(s, jobs, record::GripperAction(view_.open_finger_m));
    if (c.close && !view_.held) Do(s, jobs, record::GripperAction(0.0));
    if (c.grasp) Do(s, jobs, record::GraspAction());
    if (c.release) Do(s, jobs, record::ReleaseAction());
  }

  void StartRecording(StudioState& s) {
    if (!active()) Start(s);
    try {
      // observations on the studio's observer, or the job's gl inside a teleop job
      world_->recorder = std::make_unique<record::Recorder>(path_, *world_->teleop, context_, [&s](const scene::Scene& scene) {
        if (const TeleopWorkerGl* gl = CurrentTeleopJobGl()) return gl->Observe(scene);
        return s.observer->Observe(scene);
      });
      view_.recorded_steps = world_->recorder->steps();
      s.log.Info(std::string("teleop: recording to ") + path_);
    } catch (const std::exception& e) {
      s.log.Error(std::string("teleop: cannot record: ") + e.what());
    }
  }

  // between jobs (the studio shuts its queue down before the panels go)
  void StopRecording(StudioState* s) {
    if (!recording()) return;
    record::Recorder& recorder = *world_->recorder;
    try {
      const int steps = recorder.steps();
      recorder.Close();
      if (s) s->log.Info("teleop: recorded " + std::to_string(steps) + " step(s) to " + recorder.path().string());
    } catch (const std::exception& e) {
      if (s) s->log.Error(std::string("teleop: ") + e.what());
    }
    world_->recorder.reset();
  }

  void DrawRecordingControls(StudioState& s, bool busy) {
    ImGui::Separator();
    ImGui::SetNextItemWidth(-1);
    ImGui::InputText("##bag", path_, sizeof(path_));
    RecordWidget(s, "teleop.path", !busy);
    const bool rec = recording();
    if (!rec) {
      if (ImGui::Button("Record")) StartRecording(s);
      RecordWidget(s, "teleop.record", !busy);
    } else {
      if (ImGui::Button("Stop recording")) StopRecording(&s);
      RecordWidget(s, "teleop.stop_record", !busy);
      ImGui::SameLine();
      ImGui::Text("%d step(s) recorded", view_.recorded_steps);
    }
    ImGui::SameLine();
    ImGui::BeginDisabled(rec);
    if (ImGui::Button("Play back")) StartPlayback(s);
    ImGui::EndDisabled();
    RecordWidget(s, "teleop.play", !busy && !rec);
  }

  void StartPlayback(StudioState& s) {
    try {
      MakeContext(s);
      auto player = std::make_unique<record::Player>(record::ReadRecording(path_, s.robot), s.robot, context_);
      play_status_ = player->initialize();
      play_next_ = player->next_step();
      play_report_ = player->report();
      s.robot_q = player->teleop().q();
      s.SetScene(player->teleop().Scene(), "playback start", false);
      s.log.Info(std::string("teleop: playing ") + path_ + " (" + std::to_string(player->recording().actions.size()) + " steps)");
      world_.reset();
      play_world_ = std::make_shared<TeleopWorld>(s.robot, s.observer->config());
      play_world_->player = std::move(player);
    } catch (const std::exception& e) {
      s.log.Error(std::string("teleop: cannot play: ") + e.what());
    }
  }

  // one recorded action at a time as a job (a push takes its ~0.4 s on the worker), the next
  // once the last one's result is shown; the verdict once done
  void DrawPlayback(StudioState& s, JobQueue& jobs) {
    const bool busy = jobs.busy(kJob);
    if (!busy && play_status_ == StepStatus::IN_PROGRESS) {
      const std::shared_ptr<TeleopWorld> world = play_world_;
      const motion::MotionConfig motion = context_.motion;
      jobs.Submit(kJob, [this, world, motion](const CancelFlag&) -> JobQueue::Apply {
        auto r = std::make_shared<const PlaybackStepResult>(RunPlaybackStep(*world, motion));
        return [this, world, r](StudioState& st) { FinishPlaybackStep(st, *world, *r); };
      });
    }
    const record::ReplayReport& r = play_report_;
    ImGui::Text("playing %s: step %d of %d%s", path_, play_next_, r.total_steps,
                busy ? " (the next one running in the background)" : "");
    RecordWidget(s, "teleop.playing");
    if (play_status_ != StepStatus::IN_PROGRESS) {
      StatusText(s, r.reproduced, r.reproduced ? "every recorded snapshot reproduced"
                                               : "not reproduced: step " + std::to_string(r.first_mismatch) + ": " +
                                                     r.first_mismatch_what);
    }
    // the player is the job's while a step runs
    ImGui::BeginDisabled(busy);
    if (ImGui::Button("Close playback")) play_world_.reset();
    ImGui::EndDisabled();
    RecordWidget(s, "teleop.close_playback", !busy);
  }

  void FinishPlaybackStep(StudioState& s, const TeleopWorld& world, const PlaybackStepResult& r) {
    if (&world != play_world_.get()) return;
    play_status_ = r.status;
    play_next_ = r.next_step;
    play_report_ = r.report;
    if (!r.error.empty()) {
      s.log.Error("replay: " + r.error);
      return;
    }
    s.robot_q = r.q;
    s.SetScene(r.scene, "playback step " + std::to_string(r.next_step), false);
    if (play_status_ != StepStatus::IN_PROGRESS) {
      s.log.Info(std::string("replay: ") + (r.report.reproduced ? "every snapshot reproduced" : "NOT reproduced: " + r.report.first_mismatch_what));
    }
  }

  // the teleop world and its recorder; a job in flight holds it too
  std::shared_ptr<TeleopWorld> world_;
  TeleopView view_;
  record::ActionContext context_;
  // a recording played back; a playback step in flight holds it too
  std::shared_ptr<TeleopWorld> play_world_;
  int play_next_ = 0;
  record::ReplayReport play_report_;
  std::string in_flight_;  // what the job in flight does
  bool refused_ = false, cancelling_ = false;
  bool follow_as_state_ = false;  // the scene changed elsewhere while a job ran
  StepStatus play_status_ = StepStatus::FAILED;
  char path_[512] = "out/teleop.bag";
  long scene_version_ = -1;
  size_t history_size_ = 0;
  bool started_from_flag_ = false;
  std::optional<GamepadInput> pad_before_;
  int joint_ = 0, pending_joint_ = -1;
  float pending_value_ = 0.0f;
  float joint_step_deg_ = 2.0f, step_mm_ = 10.0f, step_deg_ = 5.0f;
  std::optional<Eigen::Vector2i> drag_start_;
};

}  // namespace

std::unique_ptr<Panel> MakeTeleopPanel() { return std::make_unique<TeleopPanel>(); }

}  // namespace pushtamp::ui
