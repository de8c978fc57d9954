#pragma once

// the gripper commands the bridge sends: franka_gripper's two actions' goals, field for field.
// debian packages no franka_msgs (nor control_msgs), so each goal travels as json in a
// std_msgs/String on its own topic, with the action goal's field names and nesting:
//   move  {"width": w, "speed": v}
//   grasp {"width": w, "epsilon": {"inner": a, "outer": b}, "speed": v, "force": f}
// a relay on the robot pc turns each into franka_gripper's MoveGoal / GraspGoal (docs/ros.md).
// plain c++ (built with ros_io, c++17): no ros types.
#include <string>

namespace pushtamp::ros_bridge {

struct GripperGoal {
  enum class Kind { kMove, kGrasp };
  Kind kind = Kind::kMove;
  double width_m = 0.0;    // move: the width to go to; grasp: the object's width
  double speed_mps = 0.1;  // of the width
  // grasp only: the grasp holds when the fingers stop within [width - inner, width + outer],
  // pressing with force
  double epsilon_inner_m = 0.005, epsilon_outer_m = 0.005;
  double force_n = 0.0;
};

std::string GripperGoalJson(const GripperGoal& goal);
// throws pushtamp::Error naming the field that is missing, negative or not a number
GripperGoal GripperGoalFromJson(GripperGoal::Kind kind, const std::string& text);
// the width the fingers close toward: a move's width; a grasp's width less its inner tolerance
// (a franka hand closes until it stalls on the object, and beyond that only to the tolerance's end)
double GripperTargetWidth(const GripperGoal& goal);

}  // namespace pushtamp::ros_bridge
