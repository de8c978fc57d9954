#pragma once

// a gamepad as glfw reports it (GLFWgamepadstate: axes and buttons in glfw's standard layout,
// the same indices as GLFW_GAMEPAD_AXIS_* / GLFW_GAMEPAD_BUTTON_*), and the pure mapping from it
// to teleoperation commands. the windowed host polls glfw each frame into StudioState::gamepad;
// the teleop panel applies what MapGamepad says. no glfw here, so the mapping is testable.
#include <array>
#include <string>

#include <Eigen/Core>

namespace pushtamp::ui {

namespace gamepad {
// glfw's indices (static_assert'ed against glfw3.h in ui/windowed.cpp)
enum Axis { kLeftX = 0, kLeftY = 1, kRightX = 2, kRightY = 3, kLeftTrigger = 4, kRightTrigger = 5, kNumAxes = 6 };
enum Button {
  kA = 0, kB = 1, kX = 2, kY = 3, kLeftBumper = 4, kRightBumper = 5, kBack = 6, kStart = 7, kGuide = 8,
  kLeftThumb = 9, kRightThumb = 10, kDpadUp = 11, kDpadRight = 12, kDpadDown = 13, kDpadLeft = 14, kNumButtons = 15
};
}  // namespace gamepad

// sticks in [-1, 1] (y down: pushing a stick up gives -1), triggers -1 released .. +1 pressed,
// buttons 0 / 1
struct GamepadInput {
  std::array<float, gamepad::kNumAxes> axes{0, 0, 0, 0, -1, -1};
  std::array<unsigned char, gamepad::kNumButtons> buttons{};
  std::string name;  // glfwGetGamepadName, for the panel
};

struct GamepadSettings {
  float dead_zone = 0.2f;       // |axis| below this is 0; above, rescaled so the output starts at 0
  double tool_step_m = 0.0025;  // tool translation per frame at full deflection
  double yaw_step_rad = 0.0109; // tool yaw per frame at full deflection
  double joint_step_rad = 0.0087;  // joint jog per frame with a trigger fully pressed
  int num_joints = 7;
};

// what one frame of gamepad input asks for. the mapping:
//   left stick up / down    tool +x / -x      left stick left / right   tool +y / -y
//   right stick up / down   tool +z / -z      right stick left / right  yaw + / -
//   right / left trigger    the selected joint + / -
//   d-pad right / left      select the next / previous joint (on press)
//   A grasp, B release, X open the gripper, Y close it (on press)
struct GamepadCommands {
  Eigen::Vector3d dp_W = Eigen::Vector3d::Zero();  // a tool jog in the world frame
  double dyaw_rad = 0.0;
  int joint = 0;                // the selected arm joint after this frame (0-based)
  double joint_delta_rad = 0.0; // a jog of that joint
  bool grasp = false, release = false, open = false, close = false;
  bool tool_jog() const { return dp_W.squaredNorm() > 0.0 || dyaw_rad != 0.0; }
};

// "a", "b", "x", "y", "lb", "rb", "back", "start", "guide", "left_thumb", "right_thumb",
// "dpad_up", "dpad_right", "dpad_down", "dpad_left" -> its index; -1 for another name
int GamepadButtonFromName(const std::string& name);

// an axis with the dead zone applied: 0 inside it, else sign(v) (|v| - dz) / (1 - dz), clamped
float DeadZone(float value, float dead_zone);

// now: this frame's state; before: the last frame's (buttons act on press only); joint: the
// joint selected before this frame
GamepadCommands MapGamepad(const GamepadInput& now, const GamepadInput& before, int joint,
                           const GamepadSettings& settings = {});

}  // namespace pushtamp::ui
