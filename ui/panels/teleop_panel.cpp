// the teleoperation panel: jog each joint (sliders, buttons, keys), jog the tool in cartesian space
// through ik (top-down translation and yaw), open / close the gripper, grasp and release a cube, a
// manual push dragged from start to end cell; a glfw gamepad jogs too. the arm moves in its own
// bullet world (engine/teleop) and the studio's scene follows it. records the session to a ros bag
// (engine/record; pushtamp-studio --record FILE.bag starts recording at once) and plays a
// recording back, one action per frame, saying whether every snapshot was reproduced.
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "engine/push/push_executor.h"
#include "engine/record/recorder.h"
#include "engine/record/replay.h"
#include "ui/gamepad.h"
#include "ui/panel.h"
#include "ui/panels/image_overlay.h"

namespace pushtamp::ui {

namespace {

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
  void HandleKeys(StudioState& s, JobQueue&) override {
    if (!s.record_path.empty() && !started_from_flag_) {
      // pushtamp-studio --record: teleoperation and recording from the first frame, until the
      // path is cleared
      started_from_flag_ = true;
      Start(s);
      std::snprintf(path_, sizeof(path_), "%s", s.record_path.c_str());
      StartRecording(s);
    }
    if (started_from_flag_ && s.record_path.empty() && recorder_) StopRecording(&s);
    if (teleop_ && !player_) Follow(s);
    if (teleop_ && !player_) ApplyGamepad(s);
    if (!teleop_ || player_ || ImGui::GetIO().WantTextInput) return;
    for (int j = 0; j < 7; ++j) {
      if (ImGui::IsKeyPressed('1' + j, false)) joint_ = j;
    }
    if (ImGui::IsKeyPressed('=', true)) Do(s, record::JogJointAction(joint_, JointStep()));
    if (ImGui::IsKeyPressed('-', true)) Do(s, record::JogJointAction(joint_, -JointStep()));
    const double d = step_mm_ / 1000.0, yaw = step_deg_ * M_PI / 180.0;
    const struct {
      int key;
      Eigen::Vector3d dp;
      double dyaw;
    } moves[] = {{'I', {d, 0, 0}, 0}, {'K', {-d, 0, 0}, 0}, {'J', {0, d, 0}, 0}, {'L', {0, -d, 0}, 0},
                 {'U', {0, 0, d}, 0}, {'O', {0, 0, -d}, 0}, {'N', {0, 0, 0}, yaw}, {'M', {0, 0, 0}, -yaw}};
    for (const auto& m : moves) {
      if (ImGui::IsKeyPressed(m.key, true)) Do(s, record::JogToolAction(m.dp, m.dyaw));
    }
    if (ImGui::IsKeyPressed('G', false)) Do(s, record::GraspAction());
    if (ImGui::IsKeyPressed('B', false)) Do(s, record::ReleaseAction());
  }

  void Draw(StudioState& s, JobQueue&) override {
    if (player_) {
      DrawPlayback(s);
      return;
    }
    if (!teleop_) {
      ImGui::TextWrapped("Jog the arm in bullet from the current scene; cubes react to it.");
      if (ImGui::Button("Start teleoperation")) Start(s);
      RecordWidget(s, "teleop.start");
      DrawRecordingControls(s);
      return;
    }
    if (s.gamepad) ImGui::Text("gamepad: %s (sticks jog the tool, triggers joint %d)", s.gamepad->name.c_str(), joint_ + 1);
    DrawJoints(s);
    DrawTool(s);
    DrawGripper(s);
    DrawPushGrid(s);
    DrawRecordingControls(s);
    if (ImGui::Button("Stop teleoperation")) {
      StopRecording(&s);
      teleop_.reset();
    }
    RecordWidget(s, "teleop.stop");
  }

 private:
  double JointStep() const { return joint_step_deg_ * M_PI / 180.0; }

  // pushes run through the default push executor on the studio's observer, made on first use
  void MakeContext(StudioState& s) {
    if (context_.pusher) return;
    context_.motion = motion::DefaultMotionConfig();
    context_.pusher = [this, &s]() -> push::PushExecutor& {
      if (!executor_) {
        executor_ = std::make_unique<push::PushExecutor>(s.robot, *s.observer, push::DefaultPushConfig(), context_.motion);
      }
      return *executor_;
    };
  }

  void Start(StudioState& s) {
    teleop::Snapshot start{s.scene, s.robot_q, std::nullopt, 0.0};
    teleop_ = std::make_unique<teleop::Teleop>(s.robot, start);
    MakeContext(s);
    scene_version_ = s.scene_version;
    history_size_ = s.history.size();
    s.log.Info("teleop: started from the current scene");
  }

  // a change of the scene made elsewhere (the push panel, a new scene): the teleop world follows,
  // and a recording notes it (a push as a push action, anything else as a new state)
  void Follow(StudioState& s) {
    if (s.scene_version == scene_version_) return;
    const teleop::Snapshot now{s.scene, s.robot_q, std::nullopt, teleop_->time_s()};
    if (recorder_) {
      // a push adds to the history; an undo or a new scene does not
      if (s.history.size() > history_size_ && s.last_push) {
        const PushCells& c = s.last_push->cells;
        nlohmann::json a = record::PushAction({c.sx, c.sy, c.ex, c.ey});
        a["by"] = "studio";
        recorder_->RecordOutcome(a, {s.last_push->valid_i.ok, s.last_push->valid_i.reason, 0}, now);
      } else {
        recorder_->RecordOutcome(record::SetStateAction(now), {true, "", 0}, now);
      }
    } else {
      teleop_->Reset(now);
    }
    scene_version_ = s.scene_version;
    history_size_ = s.history.size();
  }

  // one action through the recorder (when recording), the studio's scene and robot updated
  void Do(StudioState& s, const nlohmann::json& action) {
    if (!teleop_) return;
    try {
      const teleop::MoveResult r =
          recorder_ ? recorder_->Apply(action) : record::Apply(*teleop_, action, "teleop panel", context_);
      if (!r.ok) s.log.Warning("teleop " + action.value("type", std::string()) + ": " + r.reason);
      s.robot_q = teleop_->q();
      s.SetScene(teleop_->Scene(), "teleop " + action.dump(), false);
      scene_version_ = s.scene_version;
      history_size_ = s.history.size();
    } catch (const std::exception& e) {
      s.log.Error(std::string("teleop: ") + e.what());
    }
  }

  void DrawJoints(StudioState& s) {
    ImGui::SetNextItemWidth(100);
    ImGui::SliderFloat("deg: joint step (keys 1-7, -/=)", &joint_step_deg_, 0.1f, 10.0f, "%.1f");
    const Eigen::VectorXd q = teleop_->q_arm();
    for (int j = 0; j < 7; ++j) {
      const robot::Joint& joint = s.robot.tree.position_joint(s.robot.arm[j]);
      ImGui::PushID(j);
      if (ImGui::SmallButton("-")) Do(s, record::JogJointAction(j, -JointStep()));
      RecordWidget(s, "teleop.joint" + std::to_string(j + 1) + ".minus");
      ImGui::SameLine();
      if (ImGui::SmallButton("+")) Do(s, record::JogJointAction(j, JointStep()));
      RecordWidget(s, "teleop.joint" + std::to_string(j + 1) + ".plus");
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
        Do(s, record::JogJointAction(j, pending_value_ - q[j]));
        pending_joint_ = -1;
      }
      RecordWidget(s, "teleop.joint" + std::to_string(j + 1));
      ImGui::PopID();
    }
  }

  void DrawTool(StudioState& s) {
    const Eigen::Isometry3d X = teleop_->ToolPose();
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
      if (ImGui::Button(buttons[k].label)) Do(s, record::JogToolAction(buttons[k].dp, buttons[k].dyaw));
      RecordWidget(s, buttons[k].widget);
    }
  }

  void DrawGripper(StudioState& s) {
    const auto between = teleop_->CubeBetweenFingers();
    ImGui::Text("gripper %.1f mm each finger; %s", teleop_->finger_m() * 1000.0,
                teleop_->held() ? ("holding " + teleop_->held()->block).c_str()
                                : between ? (*between + " between the fingers").c_str() : "nothing between the fingers");
    const bool held = teleop_->held().has_value();
    ImGui::BeginDisabled(held);
    if (ImGui::Button("Open")) Do(s, record::GripperAction(teleop_->options().open_finger_m));
    RecordWidget(s, "teleop.open", !held);
    ImGui::SameLine();
    if (ImGui::Button("Close")) Do(s, record::GripperAction(0.0));
    RecordWidget(s, "teleop.close", !held);
    ImGui::SameLine();
    ImGui::BeginDisabled(!between);
    if (ImGui::Button("Grasp (G)")) Do(s, record::GraspAction());
    RecordWidget(s, "teleop.grasp", !held && between);
    ImGui::EndDisabled();
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!held);
    if (ImGui::Button("Release (B)")) Do(s, record::ReleaseAction());
    RecordWidget(s, "teleop.release", held);
    ImGui::EndDisabled();
  }

  // drag from the start cell to the end cell over the object image: one manual push
  void DrawPushGrid(StudioState& s) {
    const perception::GridSpec& g = s.observation.object_grid;
    const double ex = g.max_xy_m.x() - g.min_xy_m.x(), ey = g.max_xy_m.y() - g.min_xy_m.y();
    const float w = std::floor(std::min(ImGui::GetContentRegionAvail().x, 150.0f));
    const float h = std::floor(w * static_cast<float>(ex / ey));
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##teleop_grid", ImVec2(std::max(w, 1.0f), std::max(h, 1.0f)));
    RecordWidget(s, "teleop.grid", !teleop_->held());
    const ImageOnScreen image{p0.x, p0.y, w, h, g.min_xy_m, g.max_xy_m};
    const ImVec2 m = ImGui::GetIO().MousePos;
    int ix = 0, iy = 0;
    const bool on_cell = image.Inside(m.x, m.y) && s.grid.CellOf(image.ToWorld(m.x, m.y), &ix, &iy);
    if (ImGui::IsItemActivated() && on_cell) drag_start_ = Eigen::Vector2i(ix, iy);
    if (ImGui::IsItemDeactivated() && drag_start_) {
      if (on_cell && Eigen::Vector2i(ix, iy) != *drag_start_) {
        Do(s, record::PushAction({drag_start_->x(), drag_start_->y(), ix, iy}));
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
  void ApplyGamepad(StudioState& s) {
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
    if (c.tool_jog()) Do(s, record::JogToolAction(c.dp_W, c.dyaw_rad));
    if (c.joint_delta_rad != 0.0) Do(s, record::JogJointAction(c.joint, c.joint_delta_rad));
    if (c.open && !teleop_->held()) Do(s, record::GripperAction(teleop_->options().open_finger_m));
    if (c.close && !teleop_->held()) Do(s, record::GripperAction(0.0));
    if (c.grasp) Do(s, record::GraspAction());
    if (c.release) Do(s, record::ReleaseAction());
  }

  void StartRecording(StudioState& s) {
    if (!teleop_) Start(s);
    try {
      recorder_ = std::make_unique<record::Recorder>(
          path_, *teleop_, context_, [&s](const scene::Scene& scene) { return s.observer->Observe(scene); });
      s.log.Info(std::string("teleop: recording to ") + path_);
    } catch (const std::exception& e) {
      s.log.Error(std::string("teleop: cannot record: ") + e.what());
    }
  }

  void StopRecording(StudioState* s) {
    if (!recorder_) return;
    try {
      const int steps = recorder_->steps();
      recorder_->Close();
      if (s) s->log.Info("teleop: recorded " + std::to_string(steps) + " step(s) to " + recorder_->path().string());
    } catch (const std::exception& e) {
      if (s) s->log.Error(std::string("teleop: ") + e.what());
    }
    recorder_.reset();
  }

  void DrawRecordingControls(StudioState& s) {
    ImGui::Separator();
    ImGui::SetNextItemWidth(-1);
    ImGui::InputText("##bag", path_, sizeof(path_));
    RecordWidget(s, "teleop.path");
    if (!recorder_) {
      if (ImGui::Button("Record")) StartRecording(s);
      RecordWidget(s, "teleop.record");
    } else {
      if (ImGui::Button("Stop recording")) StopRecording(&s);
      RecordWidget(s, "teleop.stop_record");
      ImGui::SameLine();
      ImGui::Text("%d step(s) recorded", recorder_->steps());
    }
    ImGui::SameLine();
    ImGui::BeginDisabled(recorder_ != nullptr);
    if (ImGui::Button("Play back")) StartPlayback(s);
    ImGui::EndDisabled();
    RecordWidget(s, "teleop.play", recorder_ == nullptr);
  }

  void StartPlayback(StudioState& s) {
    try {
      player_ = std::make_unique<record::Player>(record::ReadRecording(path_, s.robot), s.robot, context_);
      MakeContext(s);
      play_status_ = player_->initialize();
      teleop_.reset();
      ShowPlayer(s);
      s.log.Info(std::string("teleop: playing ") + path_ + " (" + std::to_string(player_->recording().actions.size()) + " steps)");
    } catch (const std::exception& e) {
      player_.reset();
      s.log.Error(std::string("teleop: cannot play: ") + e.what());
    }
  }

  void ShowPlayer(StudioState& s) {
    s.robot_q = player_->teleop().q();
    s.SetScene(player_->teleop().Scene(), "playback step " + std::to_string(player_->next_step()), false);
  }

  // one recorded action per frame; the verdict once done
  void DrawPlayback(StudioState& s) {
    const record::ReplayReport& r = player_->report();
    if (play_status_ == StepStatus::IN_PROGRESS) {
      try {
        play_status_ = player_->step();
        ShowPlayer(s);
        if (play_status_ != StepStatus::IN_PROGRESS) {
          s.log.Info(std::string("replay: ") + (r.reproduced ? "every snapshot reproduced" : "NOT reproduced: " + r.first_mismatch_what));
        }
      } catch (const std::exception& e) {
        play_status_ = StepStatus::FAILED;
        s.log.Error(std::string("replay: ") + e.what());
      }
    }
    ImGui::Text("playing %s: step %d of %d", path_, player_->next_step(), r.total_steps);
    if (play_status_ != StepStatus::IN_PROGRESS) {
      StatusText(s, r.reproduced, r.reproduced ? "every recorded snapshot reproduced"
                                               : "not reproduced: step " + std::to_string(r.first_mismatch) + ": " +
                                                     r.first_mismatch_what);
    }
    if (ImGui::Button("Close playback")) player_.reset();
    RecordWidget(s, "teleop.close_playback");
  }

  std::unique_ptr<teleop::Teleop> teleop_;
  record::ActionContext context_;
  std::unique_ptr<push::PushExecutor> executor_;
  std::unique_ptr<record::Recorder> recorder_;
  std::unique_ptr<record::Player> player_;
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
