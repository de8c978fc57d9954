#include "ui/gamepad.h"

#include <algorithm>
#include <cmath>

namespace pushtamp::ui {

int GamepadButtonFromName(const std::string& name) {
  static const char* names[gamepad::kNumButtons] = {"a",          "b",           "x",       "y",          "lb",
                                                    "rb",         "back",        "start",   "guide",      "left_thumb",
                                                    "right_thumb", "dpad_up",    "dpad_right", "dpad_down", "dpad_left"};
  for (int b = 0; b < gamepad::kNumButtons; ++b) {
    if (name == names[b]) return b;
  }
  return -1;
}

float DeadZone(float value, float dead_zone) {
  const float a = std::abs(value);
  if (!(a > dead_zone) || dead_zone >= 1.0f) return 0.0f;
  const float scaled = std::min((a - dead_zone) / (1.0f - dead_zone), 1.0f);
  return value < 0 ? -scaled : scaled;
}

GamepadCommands MapGamepad(const GamepadInput& now, const GamepadInput& before, int joint,
                           const GamepadSettings& settings) {
  using namespace gamepad;
  GamepadCommands c;
  auto axis = [&](int a) { return static_cast<double>(DeadZone(now.axes[a], settings.dead_zone)); };
  // a trigger rests at -1: 0 released .. 1 pressed, then the dead zone
  auto trigger = [&](int a) {
    return static_cast<double>(DeadZone(0.5f * (now.axes[a] + 1.0f), settings.dead_zone));
  };
  auto pressed = [&](int b) { return now.buttons[b] != 0 && before.buttons[b] == 0; };
  // sticks: up is -1, so up moves +x / +z; left is -1, so left moves +y / turns +yaw
  c.dp_W = Eigen::Vector3d(-axis(kLeftY), -axis(kLeftX), -axis(kRightY)) * settings.tool_step_m;
  c.dyaw_rad = -axis(kRightX) * settings.yaw_step_rad;
  c.joint = std::clamp(joint, 0, settings.num_joints - 1);
  if (pressed(kDpadRight)) c.joint = std::min(c.joint + 1, settings.num_joints - 1);
  if (pressed(kDpadLeft)) c.joint = std::max(c.joint - 1, 0);
  c.joint_delta_rad = (trigger(kRightTrigger) - trigger(kLeftTrigger)) * settings.joint_step_rad;
  c.grasp = pressed(kA);
  c.release = pressed(kB);
  c.open = pressed(kX);
  c.close = pressed(kY);
  return c;
}

}  // namespace pushtamp::ui
