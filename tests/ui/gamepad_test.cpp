// the mapping from a gamepad's axes and buttons (glfw's layout) to teleoperation commands
#include "ui/gamepad.h"

#include <gtest/gtest.h>

namespace {

using pushtamp::ui::DeadZone;
using pushtamp::ui::GamepadButtonFromName;
using pushtamp::ui::GamepadCommands;
using pushtamp::ui::GamepadInput;
using pushtamp::ui::GamepadSettings;
using pushtamp::ui::MapGamepad;
namespace gp = pushtamp::ui::gamepad;

GamepadSettings Settings() {
  GamepadSettings s;
  s.dead_zone = 0.2f;
  s.tool_step_m = 0.004;
  s.yaw_step_rad = 0.02;
  s.joint_step_rad = 0.01;
  return s;
}

GamepadInput With(int axis, float value) {
  GamepadInput pad;
  pad.axes[axis] = value;
  return pad;
}

bool Nothing(const GamepadCommands& c) {
  return !c.tool_jog() && c.joint_delta_rad == 0.0 && !c.grasp && !c.release && !c.open && !c.close;
}

TEST(Gamepad, DeadZoneIsZeroInsideAndContinuousOutside) {
  EXPECT_EQ(DeadZone(0.0f, 0.2f), 0.0f);
  EXPECT_EQ(DeadZone(0.19f, 0.2f), 0.0f);
  EXPECT_EQ(DeadZone(-0.2f, 0.2f), 0.0f);
  EXPECT_NEAR(DeadZone(0.21f, 0.2f), 0.0125f, 1e-6);  // starts at 0, no jump
  EXPECT_NEAR(DeadZone(0.6f, 0.2f), 0.5f, 1e-6);
  EXPECT_NEAR(DeadZone(-0.6f, 0.2f), -0.5f, 1e-6);
  EXPECT_EQ(DeadZone(1.0f, 0.2f), 1.0f);
  EXPECT_EQ(DeadZone(-1.0f, 0.2f), -1.0f);
  EXPECT_EQ(DeadZone(1.5f, 0.2f), 1.0f);  // clamped
}

TEST(Gamepad, AtRestOrInsideTheDeadZoneNothingHappens) {
  const GamepadInput rest;
  EXPECT_TRUE(Nothing(MapGamepad(rest, rest, 3, Settings())));
  GamepadInput small = rest;
  for (int a = 0; a < 4; ++a) small.axes[a] = a % 2 ? -0.15f : 0.15f;
  small.axes[gp::kLeftTrigger] = small.axes[gp::kRightTrigger] = -1.0f + 2 * 0.15f;  // triggers 15 % pressed
  const GamepadCommands c = MapGamepad(small, rest, 3, Settings());
  EXPECT_TRUE(Nothing(c));
  EXPECT_EQ(c.joint, 3);
}

TEST(Gamepad, EachStickAxisJogsItsToolDirection) {
  const GamepadInput rest;
  const GamepadSettings s = Settings();
  struct Case {
    int axis;
    float value;
    Eigen::Vector3d dp;
    double dyaw;
  } cases[] = {
      {gp::kLeftY, -1.0f, {0.004, 0, 0}, 0},   // left stick up: +x
      {gp::kLeftY, 1.0f, {-0.004, 0, 0}, 0},   // down: -x
      {gp::kLeftX, -1.0f, {0, 0.004, 0}, 0},   // left: +y
      {gp::kLeftX, 1.0f, {0, -0.004, 0}, 0},   // right: -y
      {gp::kRightY, -1.0f, {0, 0, 0.004}, 0},  // right stick up: +z
      {gp::kRightY, 1.0f, {0, 0, -0.004}, 0},  // down: -z
      {gp::kRightX, -1.0f, {0, 0, 0}, 0.02},   // left: +yaw
      {gp::kRightX, 1.0f, {0, 0, 0}, -0.02},   // right: -yaw
      {gp::kLeftY, -0.6f, {0.002, 0, 0}, 0},   // half way past the dead zone: half a step
  };
  for (const Case& k : cases) {
    const GamepadCommands c = MapGamepad(With(k.axis, k.value), rest, 0, s);
    EXPECT_TRUE(c.dp_W.isApprox(k.dp, 1e-6) || (k.dp.isZero() && c.dp_W.isZero()))
        << "axis " << k.axis << " = " << k.value << ": " << c.dp_W.transpose();
    EXPECT_NEAR(c.dyaw_rad, k.dyaw, 1e-9) << "axis " << k.axis;
    EXPECT_TRUE(c.tool_jog());
    EXPECT_EQ(c.joint_delta_rad, 0.0);
    EXPECT_FALSE(c.grasp || c.release || c.open || c.close);
  }
  // both sticks at once: one jog with every component
  GamepadInput both = rest;
  both.axes[gp::kLeftY] = -1.0f;
  both.axes[gp::kLeftX] = 1.0f;
  both.axes[gp::kRightY] = 1.0f;
  both.axes[gp::kRightX] = -1.0f;
  const GamepadCommands c = MapGamepad(both, rest, 0, s);
  EXPECT_TRUE(c.dp_W.isApprox(Eigen::Vector3d(0.004, -0.004, -0.004), 1e-6));
  EXPECT_NEAR(c.dyaw_rad, 0.02, 1e-9);
}

TEST(Gamepad, TriggersJogTheSelectedJointAndTheDpadSelectsIt) {
  const GamepadInput rest;
  const GamepadSettings s = Settings();
  GamepadCommands c = MapGamepad(With(gp::kRightTrigger, 1.0f), rest, 2, s);
  EXPECT_EQ(c.joint, 2);
  EXPECT_NEAR(c.joint_delta_rad, 0.01, 1e-9);
  EXPECT_FALSE(c.tool_jog());
  c = MapGamepad(With(gp::kLeftTrigger, 1.0f), rest, 2, s);
  EXPECT_NEAR(c.joint_delta_rad, -0.01, 1e-9);
  // both pressed fully: they cancel
  GamepadInput both = With(gp::kLeftTrigger, 1.0f);
  both.axes[gp::kRightTrigger] = 1.0f;
  EXPECT_EQ(MapGamepad(both, rest, 2, s).joint_delta_rad, 0.0);
  // d-pad right / left on press: next / previous joint, within 0..6
  GamepadInput right = rest, left = rest;
  right.buttons[gp::kDpadRight] = 1;
  left.buttons[gp::kDpadLeft] = 1;
  EXPECT_EQ(MapGamepad(right, rest, 2, s).joint, 3);
  EXPECT_EQ(MapGamepad(left, rest, 2, s).joint, 1);
  EXPECT_EQ(MapGamepad(right, rest, 6, s).joint, 6);
  EXPECT_EQ(MapGamepad(left, rest, 0, s).joint, 0);
  // held: no further change
  EXPECT_EQ(MapGamepad(right, right, 2, s).joint, 2);
  // a trigger with a joint chosen in the same frame jogs the new joint
  right.axes[gp::kRightTrigger] = 1.0f;
  c = MapGamepad(right, rest, 2, s);
  EXPECT_EQ(c.joint, 3);
  EXPECT_NEAR(c.joint_delta_rad, 0.01, 1e-9);
}

TEST(Gamepad, ButtonsWorkTheGripperOnPressOnly) {
  const GamepadInput rest;
  const GamepadSettings s = Settings();
  struct Case {
    int button;
    bool GamepadCommands::*flag;
  } cases[] = {{gp::kA, &GamepadCommands::grasp},
               {gp::kB, &GamepadCommands::release},
               {gp::kX, &GamepadCommands::open},
               {gp::kY, &GamepadCommands::close}};
  for (const Case& k : cases) {
    GamepadInput down = rest;
    down.buttons[k.button] = 1;
    const GamepadCommands pressed = MapGamepad(down, rest, 0, s);
    EXPECT_TRUE(pressed.*k.flag) << "button " << k.button;
    EXPECT_EQ(static_cast<int>(pressed.grasp) + pressed.release + pressed.open + pressed.close, 1) << k.button;
    EXPECT_FALSE(pressed.tool_jog());
    // held from the last frame: nothing again; released: nothing
    EXPECT_TRUE(Nothing(MapGamepad(down, down, 0, s))) << "button " << k.button;
    EXPECT_TRUE(Nothing(MapGamepad(rest, down, 0, s))) << "button " << k.button;
  }
  // the bumpers, start and the rest do nothing
  for (int b : {gp::kLeftBumper, gp::kRightBumper, gp::kBack, gp::kStart, gp::kGuide, gp::kDpadUp, gp::kDpadDown}) {
    GamepadInput down = rest;
    down.buttons[b] = 1;
    EXPECT_TRUE(Nothing(MapGamepad(down, rest, 0, s))) << "button " << b;
  }
}

TEST(Gamepad, ButtonNames) {
  EXPECT_EQ(GamepadButtonFromName("a"), gp::kA);
  EXPECT_EQ(GamepadButtonFromName("dpad_left"), gp::kDpadLeft);
  EXPECT_EQ(GamepadButtonFromName("right_thumb"), gp::kRightThumb);
  EXPECT_EQ(GamepadButtonFromName("A"), -1);
  EXPECT_EQ(GamepadButtonFromName("trigger"), -1);
}

}  // namespace
