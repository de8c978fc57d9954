#include "engine/record/action_parse.h"

#include <cmath>
#include <vector>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"

namespace pushtamp::record {

namespace {

using nlohmann::json;

// a list of joint configurations of n positions each
std::vector<Eigen::VectorXd> ReadPath(const JsonReader& r, const std::string& key, int n) {
  const json& a = r.Array(key);
  std::vector<Eigen::VectorXd> out;
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string field = r.Child(key) + "[" + std::to_string(i) + "]";
    if (!a[i].is_array() || static_cast<int>(a[i].size()) != n) {
      throw FieldError(r.source(), field, "expected an array of " + std::to_string(n) + " numbers");
    }
    Eigen::VectorXd q(n);
    for (int k = 0; k < n; ++k) {
      if (!a[i][k].is_number()) throw FieldError(r.source(), field, "expected numbers");
      q[k] = a[i][k].get<double>();
      if (!std::isfinite(q[k])) throw FieldError(r.source(), field, "must be finite");
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace

tamp::SolveResult PlanFromJson(const json& j, const std::string& source) {
  const JsonReader r(j, "plan", source);
  tamp::SolveResult plan;
  if (!r.Bool("solved")) throw FieldError(source, "plan.solved", "an executed plan must be solved");
  plan.status = tamp::Status::SOLVED;
  const json& home = r.Array("home");
  plan.home = r.Numbers("home", static_cast<int>(home.size()));
  const int n = static_cast<int>(plan.home.size());
  const json& steps = r.Array("steps");
  for (size_t i = 0; i < steps.size(); ++i) {
    const JsonReader s(steps[i], r.Child("steps") + "[" + std::to_string(i) + "]", source);
    tamp::PlanStep step;
    step.action = s.String("action");
    if (step.action != "pick" && step.action != "place") {
      throw FieldError(source, s.Child("action"), "expected \"pick\" or \"place\", got \"" + step.action + "\"");
    }
    step.block = s.String("block");
    step.finger_m = s.NonNegative("finger_m");
    // the grasp: ExecutePlan attaches a cube only where it has it in the tool frame
    step.X_TB = ReadPose(s.Object("grasp_X_TB"));
    step.to = ReadPath(s, "to", n);
    step.approach = ReadPath(s, "approach", n);
    // optional: a pick that slides the cube off a pressed neighbour before lifting it
    if (s.Has("lift")) step.lift = ReadPath(s, "lift", n);
    step.back = ReadPath(s, "back", n);
    plan.steps.push_back(std::move(step));
  }
  return plan;
}

ParsedAction ParseAction(const json& action, const std::string& source, int arm_joints) {
  if (!action.is_object()) throw FileError(source, "an action must be a json object, got " + action.dump());
  const JsonReader r(action, "", source);
  ParsedAction a;
  a.type = r.String("type");
  if (a.type == "jog_joint") {
    const long long joint = r.Integer("joint");
    if (joint < 0 || joint >= arm_joints) {
      throw FieldError(source, "joint", "arm joint " + std::to_string(joint) + " out of range 0.." +
                                            std::to_string(arm_joints - 1));
    }
    a.joint = static_cast<int>(joint);
    a.delta_rad = r.Number("delta_rad");
  } else if (a.type == "jog_tool") {
    a.dp_W = r.Numbers("dp_m", 3);
    a.dyaw_rad = r.Number("dyaw_rad");
  } else if (a.type == "move_arm") {
    a.q_arm = r.Numbers("q_rad", arm_joints);
  } else if (a.type == "gripper") {
    a.finger_m = r.NonNegative("finger_m");
  } else if (a.type == "grasp" || a.type == "release") {
  } else if (a.type == "wait") {
    const long long steps = r.Integer("steps");
    if (steps < 0 || steps > 240 * 3600) throw FieldError(source, "steps", "expected 0 .. 864000 steps");
    a.steps = static_cast<int>(steps);
  } else if (a.type == "push") {
    const Eigen::VectorXd c = r.Numbers("cells", 4);
    // checked before the casts: a double beyond int's range does not convert
    for (int k = 0; k < 4; ++k) {
      if (!(std::abs(c[k]) <= 1e6) || c[k] != std::floor(c[k])) throw FieldError(source, "cells", "expected integers");
    }
    a.cells = {static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2]), static_cast<int>(c[3])};
    a.home = r.Has("home") && r.Bool("home");
  } else if (a.type == "execute_plan") {
    a.plan = PlanFromJson(r.Get("plan"), source);
  } else if (a.type == "set_state") {
    a.snapshot = teleop::SnapshotFromJson(r.Get("snapshot"), source + " snapshot");
  } else {
    throw FieldError(source, "type", "unknown action \"" + a.type + "\"");
  }
  return a;
}

}  // namespace pushtamp::record
