#include "engine/ros/gripper_goal.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::ros_bridge {

std::string GripperGoalJson(const GripperGoal& g) {
  nlohmann::json j = {{"width", g.width_m}, {"speed", g.speed_mps}};
  if (g.kind == GripperGoal::Kind::kGrasp) {
    j["epsilon"] = {{"inner", g.epsilon_inner_m}, {"outer", g.epsilon_outer_m}};
    j["force"] = g.force_n;
  }
  return j.dump();
}

GripperGoal GripperGoalFromJson(GripperGoal::Kind kind, const std::string& text) {
  const std::string source = kind == GripperGoal::Kind::kGrasp ? "grasp goal" : "move goal";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(source + ": not json: " + e.what());
  }
  if (!j.is_object()) throw Error(source + ": expected a json object");
  const JsonReader r(j, "", source);
  GripperGoal g;
  g.kind = kind;
  g.width_m = r.NonNegative("width");
  g.speed_mps = r.Positive("speed");
  if (kind == GripperGoal::Kind::kGrasp) {
    const JsonReader e = r.Object("epsilon");
    g.epsilon_inner_m = e.NonNegative("inner");
    g.epsilon_outer_m = e.NonNegative("outer");
    g.force_n = r.Positive("force");
  }
  return g;
}

double GripperTargetWidth(const GripperGoal& g) {
  if (g.kind == GripperGoal::Kind::kMove) return g.width_m;
  return std::max(0.0, g.width_m - g.epsilon_inner_m);
}

}  // namespace pushtamp::ros_bridge
