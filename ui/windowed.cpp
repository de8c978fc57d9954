#include "ui/windowed.h"

#include <chrono>
#include <memory>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include "engine/common/error.h"
#include "engine/perception/images.h"
#include "engine/render/gl.h"
#include "ui/gamepad.h"
#include "ui/studio.h"

namespace pushtamp::ui {

namespace {

std::string last_glfw_error;

void OnGlfwError(int code, const char* text) {
  last_glfw_error = "glfw error " + std::to_string(code) + ": " + text;
}

// glfw init and terminate, and imgui's context, in one scope
struct GlfwSession {
  GLFWwindow* window = nullptr;
  bool imgui_glfw = false, imgui_gl = false;
  ~GlfwSession() {
    if (imgui_gl) ImGui_ImplOpenGL3_Shutdown();
    if (imgui_glfw) ImGui_ImplGlfw_Shutdown();
    if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
    if (window) glfwDestroyWindow(window);
    glfwTerminate();
  }
};

// ui/gamepad.h uses glfw's gamepad layout
static_assert(gamepad::kLeftX == GLFW_GAMEPAD_AXIS_LEFT_X && gamepad::kLeftY == GLFW_GAMEPAD_AXIS_LEFT_Y &&
              gamepad::kRightX == GLFW_GAMEPAD_AXIS_RIGHT_X && gamepad::kRightY == GLFW_GAMEPAD_AXIS_RIGHT_Y &&
              gamepad::kLeftTrigger == GLFW_GAMEPAD_AXIS_LEFT_TRIGGER &&
              gamepad::kRightTrigger == GLFW_GAMEPAD_AXIS_RIGHT_TRIGGER && gamepad::kNumAxes == GLFW_GAMEPAD_AXIS_LAST + 1);
static_assert(gamepad::kA == GLFW_GAMEPAD_BUTTON_A && gamepad::kB == GLFW_GAMEPAD_BUTTON_B &&
              gamepad::kX == GLFW_GAMEPAD_BUTTON_X && gamepad::kY == GLFW_GAMEPAD_BUTTON_Y &&
              gamepad::kDpadRight == GLFW_GAMEPAD_BUTTON_DPAD_RIGHT && gamepad::kDpadLeft == GLFW_GAMEPAD_BUTTON_DPAD_LEFT &&
              gamepad::kNumButtons == GLFW_GAMEPAD_BUTTON_LAST + 1);

// the first joystick that glfw maps as a gamepad, this frame; none if there is none
std::optional<GamepadInput> PollGamepad() {
  for (int jid = GLFW_JOYSTICK_1; jid <= GLFW_JOYSTICK_LAST; ++jid) {
    if (!glfwJoystickPresent(jid) || !glfwJoystickIsGamepad(jid)) continue;
    GLFWgamepadstate state;
    if (!glfwGetGamepadState(jid, &state)) continue;
    GamepadInput pad;
    for (int a = 0; a < gamepad::kNumAxes; ++a) pad.axes[a] = state.axes[a];
    for (int b = 0; b < gamepad::kNumButtons; ++b) pad.buttons[b] = state.buttons[b];
    const char* name = glfwGetGamepadName(jid);
    pad.name = name ? name : "gamepad " + std::to_string(jid);
    return pad;
  }
  return std::nullopt;
}

}  // namespace

WindowedResult RunWindowed(const StudioConfig& config, const WindowedOptions& options) {
  glfwSetErrorCallback(OnGlfwError);
  if (!glfwInit()) throw Error("studio window: glfw could not start (" + last_glfw_error + "); is DISPLAY set?");
  GlfwSession session;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  session.window = glfwCreateWindow(config.width_px, config.height_px, config.title.c_str(), nullptr, nullptr);
  if (!session.window) throw Error("studio window: no opengl 3.3 core window (" + last_glfw_error + ")");
  glfwMakeContextCurrent(session.window);
  glfwSwapInterval(options.vsync ? 1 : 0);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // layout comes from assets/config/studio.json
  ImGui::StyleColorsDark();
  session.imgui_glfw = ImGui_ImplGlfw_InitForOpenGL(session.window, true);
  session.imgui_gl = ImGui_ImplOpenGL3_Init("#version 330");
  if (!session.imgui_glfw || !session.imgui_gl) throw Error("studio window: imgui backends could not start");

  WindowedResult result;
  result.gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  // the studio (textures, renderer) must go before the context: its own scope
  {
    const auto constructing = std::chrono::steady_clock::now();
    Studio studio(config, options.scene_path);
    studio.state().record_path = options.record_path;
    auto last = std::chrono::steady_clock::now();
    const auto start = last;
    result.startup_ms = std::chrono::duration<double, std::milli>(start - constructing).count();
    while (!glfwWindowShouldClose(session.window)) {
      glfwPollEvents();
      studio.state().gamepad = PollGamepad();
      const auto now = std::chrono::steady_clock::now();
      const float dt = std::chrono::duration<float>(now - last).count();
      if (result.frames > 0) {
        // the frame before this one, from its start to this one's (input, ui, draw, swap)
        const double ms = std::chrono::duration<double, std::milli>(now - last).count();
        if (ms > result.max_frame_ms) {
          result.max_frame_ms = ms;
          result.max_frame = result.frames - 1;
        }
      }
      last = now;
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      studio.Frame(dt > 0.0f ? dt : 1.0f / 60.0f);
      ImGui::Render();
      int w = 0, h = 0;
      glfwGetFramebufferSize(session.window, &w, &h);
      const Eigen::Vector4f bg = config.Colour("background");
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, w, h);
      glClearColor(bg.x(), bg.y(), bg.z(), bg.w());
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      ++result.frames;
      const bool last_frame = options.max_frames > 0 && result.frames >= options.max_frames;
      if (last_frame && !options.screenshot_path.empty()) {
        // the back buffer before the swap
        cv::Mat flipped(h, w, CV_8UC3), rgb(h, w, CV_8UC3);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadBuffer(GL_BACK);
        glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, flipped.data);
        for (int r = 0; r < h; ++r) flipped.row(h - 1 - r).copyTo(rgb.row(r));
        perception::SaveRgbPng(options.screenshot_path, rgb);
      }
      glfwSwapBuffers(session.window);
      if (last_frame) break;
    }
    const double total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    result.mean_frame_ms = result.frames > 0 ? total_ms / result.frames : 0.0;
  }
  return result;
}

}  // namespace pushtamp::ui
