#include "ui/headless.h"

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include "engine/common/error.h"
#include "engine/render/gl.h"
#include "ui/keys.h"
#include "ui/studio.h"

namespace pushtamp::ui {

namespace {
constexpr float kFrameDtS = 1.0f / 60.0f;
}  // namespace

HeadlessDriver::HeadlessDriver(int width_px, int height_px, const render::EglOptions& egl)
    : width_px_(width_px), height_px_(height_px) {
  if (width_px < 64 || height_px < 64) throw Error("headless studio: display must be at least 64 x 64");
  context_ = render::EglContext::Create(egl);
  context_->MakeCurrent();
  IMGUI_CHECKVERSION();
  imgui_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(imgui_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // layout comes from assets/config/studio.json, never from an ini
  io.LogFilename = nullptr;
  io.DisplaySize = ImVec2(static_cast<float>(width_px), static_cast<float>(height_px));
  io.DeltaTime = kFrameDtS;
  // the same key numbering as the glfw backend (ui/keys.h)
  io.KeyMap[ImGuiKey_Tab] = keys::kTab;
  io.KeyMap[ImGuiKey_LeftArrow] = keys::kLeft;
  io.KeyMap[ImGuiKey_RightArrow] = keys::kRight;
  io.KeyMap[ImGuiKey_UpArrow] = keys::kUp;
  io.KeyMap[ImGuiKey_DownArrow] = keys::kDown;
  io.KeyMap[ImGuiKey_PageUp] = keys::kPageUp;
  io.KeyMap[ImGuiKey_PageDown] = keys::kPageDown;
  io.KeyMap[ImGuiKey_Home] = keys::kHome;
  io.KeyMap[ImGuiKey_End] = keys::kEnd;
  io.KeyMap[ImGuiKey_Insert] = keys::kInsert;
  io.KeyMap[ImGuiKey_Delete] = keys::kDelete;
  io.KeyMap[ImGuiKey_Backspace] = keys::kBackspace;
  io.KeyMap[ImGuiKey_Space] = keys::kSpace;
  io.KeyMap[ImGuiKey_Enter] = keys::kEnter;
  io.KeyMap[ImGuiKey_Escape] = keys::kEscape;
  io.KeyMap[ImGuiKey_KeyPadEnter] = keys::kKeypadEnter;
  io.KeyMap[ImGuiKey_A] = keys::kA;
  io.KeyMap[ImGuiKey_C] = keys::kC;
  io.KeyMap[ImGuiKey_V] = keys::kV;
  io.KeyMap[ImGuiKey_X] = keys::kX;
  io.KeyMap[ImGuiKey_Y] = keys::kY;
  io.KeyMap[ImGuiKey_Z] = keys::kZ;
  ImGui::StyleColorsDark();
  if (!ImGui_ImplOpenGL3_Init("#version 330")) {
    ImGui::DestroyContext(imgui_);
    throw render::NoGlContextError("headless studio: imgui's opengl3 backend could not start in " +
                                   context_->description());
  }
  screen_ = std::make_unique<ColorTarget>(width_px, height_px);
}

HeadlessDriver::~HeadlessDriver() {
  context_->MakeCurrent();
  WaitForLastFrame();
  screen_.reset();
  ImGui::SetCurrentContext(imgui_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(imgui_);
}

void HeadlessDriver::MoveMouse(float x, float y) { ImGui::GetIO().MousePos = ImVec2(x, y); }
void HeadlessDriver::SetMouseButton(int button, bool down) { ImGui::GetIO().MouseDown[button] = down; }
void HeadlessDriver::Wheel(float delta) { pending_wheel_ += delta; }
void HeadlessDriver::SetKey(int key, bool down) { ImGui::GetIO().KeysDown[key] = down; }
void HeadlessDriver::SetCtrl(bool down) { ImGui::GetIO().KeyCtrl = down; }
void HeadlessDriver::SetShift(bool down) { ImGui::GetIO().KeyShift = down; }

void HeadlessDriver::RunFrame(Studio& studio) {
  context_->MakeCurrent();
  ImGui::SetCurrentContext(imgui_);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width_px_), static_cast<float>(height_px_));
  io.DisplayFramebufferScale = ImVec2(1, 1);
  io.DeltaTime = kFrameDtS;
  io.MouseWheel = pending_wheel_;
  pending_wheel_ = 0.0f;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  studio.Frame(kFrameDtS);
  ImGui::Render();
  screen_->BindAndClear(studio.config().Colour("background"));
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  render::CheckGlError("headless frame");
  // this frame goes to the renderer; the one before it must be done
  WaitForLastFrame();
  frame_fence_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  glFlush();
  ++frames_;
}

void HeadlessDriver::WaitForLastFrame() {
  if (!frame_fence_) return;
  GLsync fence = static_cast<GLsync>(frame_fence_);
  glClientWaitSync(fence, GL_SYNC_FLUSH_COMMANDS_BIT, GL_TIMEOUT_IGNORED);
  glDeleteSync(fence);
  frame_fence_ = nullptr;
}

cv::Mat HeadlessDriver::Screenshot() const { return screen_->ReadRgb(); }

}  // namespace pushtamp::ui
