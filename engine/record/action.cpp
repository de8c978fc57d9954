#include "engine/record/action.h"

#include <cmath>

#include "engine/common/error.h"
#include "engine/common/json_reader.h"
#include "engine/push/push_executor.h"

namespace pushtamp::record {

namespace {

using nlohmann::json;

json Array(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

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
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace

json JogJointAction(int arm_joint, double delta_rad) { return {{"type", "jog_joint"}, {"joint", arm_joint}, {"delta_rad", delta_rad}}; }
json JogToolAction(const Eigen::Vector3d& dp_W, double dyaw_rad) {
  return {{"type", "jog_tool"}, {"dp_m", {dp_W.x(), dp_W.y(), dp_W.z()}}, {"dyaw_rad", dyaw_rad}};
}
json MoveArmAction(const Eigen::VectorXd& q_arm) { return {{"type", "move_arm"}, {"q_rad", Array(q_arm)}}; }
json GripperAction(double finger_m) { return {{"type", "gripper"}, {"finger_m", finger_m}}; }
json GraspAction() { return {{"type", "grasp"}}; }
json ReleaseAction() { return {{"type", "release"}}; }
json WaitAction(int steps) { return {{"type", "wait"}, {"steps", steps}}; }
json PushAction(const push::PushAction& a, bool from_home) {
  json j = {{"type", "push"}, {"cells", {a.sx, a.sy, a.ex, a.ey}}};
  if (from_home) j["home"] = true;
  return j;
}
json ExecutePlanAction(const tamp::SolveResult& plan) { return {{"type", "execute_plan"}, {"plan", tamp::ToJson(plan, true)}}; }
json SetStateAction(const teleop::Snapshot& snapshot) { return {{"type", "set_state"}, {"snapshot", teleop::ToJson(snapshot)}}; }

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
    step.to = ReadPath(s, "to", n);
    step.approach = ReadPath(s, "approach", n);
    step.back = ReadPath(s, "back", n);
    plan.steps.push_back(std::move(step));
  }
  return plan;
}

teleop::MoveResult Apply(teleop::Teleop& t, const json& action, const std::string& source, ActionContext& context) {
  if (!action.is_object()) throw FileError(source, "an action must be a json object, got " + action.dump());
  const JsonReader r(action, "", source);
  const std::string type = r.String("type");
  if (type == "jog_joint") {
    const long long joint = r.Integer("joint");
    if (joint < 0 || joint >= static_cast<long long>(t.model().arm.size())) {
      throw FieldError(source, "joint", "arm joint " + std::to_string(joint) + " out of range 0.." +
                                            std::to_string(t.model().arm.size() - 1));
    }
    return t.JogJoint(static_cast<int>(joint), r.Number("delta_rad"));
  }
  if (type == "jog_tool") return t.JogTool(r.Numbers("dp_m", 3), r.Number("dyaw_rad"));
  if (type == "move_arm") return t.MoveArmTo(r.Numbers("q_rad", static_cast<int>(t.model().arm.size())));
  if (type == "gripper") return t.SetGripper(r.NonNegative("finger_m"));
  if (type == "grasp") return t.Grasp();
  if (type == "release") return t.Release();
  if (type == "wait") {
    const long long steps = r.Integer("steps");
    if (steps < 0 || steps > 240 * 3600) throw FieldError(source, "steps", "expected 0 .. 864000 steps");
    return t.Wait(static_cast<int>(steps));
  }
  if (type == "push") {
    const Eigen::VectorXd c = r.Numbers("cells", 4);
    // checked before the casts: a double beyond int's range does not convert
    for (int k = 0; k < 4; ++k) {
      if (!(std::abs(c[k]) <= 1e6) || c[k] != std::floor(c[k])) throw FieldError(source, "cells", "expected integers");
    }
    push::PushAction a{static_cast<int>(c[0]), static_cast<int>(c[1]), static_cast<int>(c[2]), static_cast<int>(c[3])};
    const bool home = r.Has("home") && r.Bool("home");
    if (!context.pusher) throw FileError(source, "a push action needs a push executor (none was given)");
    push::PushExecutor& executor = context.pusher();
    try {
      push::CheckAction(executor.config().grid, a);
    } catch (const Error& e) {
      throw FieldError(source, "cells", e.what());
    }
    if (!home) return t.Push(executor, a);
    // the hybrid planner's pushes start and end at the scene's start configuration
    if (t.held()) return {false, "a cube is held: release it before pushing", 0};
    const scene::Scene scene = t.Scene();
    const Eigen::VectorXd q_home =
        t.model().FullPositions(Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7), scene.robot.finger_m);
    t.Reset({scene, q_home, std::nullopt, t.time_s()});
    const teleop::MoveResult out = t.Push(executor, a);
    t.Reset({t.Scene(), q_home, std::nullopt, t.time_s()});
    return out;
  }
  if (type == "execute_plan") {
    const tamp::SolveResult plan = PlanFromJson(r.Get("plan"), source);
    if (t.held()) return {false, "a cube is held: release it before executing a plan", 0};
    if (plan.home.size() != t.q().size()) throw FieldError(source, "plan.home", "wrong number of joint positions");
    const tamp::ExecutionResult e = tamp::ExecutePlan(t.model(), t.Scene(), plan, context.motion);
    teleop::MoveResult out;
    out.ok = e.all_on_plate() && e.problems.empty();
    for (const std::string& p : e.problems) out.reason += (out.reason.empty() ? "" : "; ") + p;
    const double dt = t.world().options().time_step_s;
    out.steps = static_cast<int>(std::lround(e.simulated_s / dt));
    t.Reset({e.scene_after, plan.home, std::nullopt, t.time_s() + e.simulated_s});
    return out;
  }
  if (type == "set_state") {
    teleop::Snapshot snapshot = teleop::SnapshotFromJson(r.Get("snapshot"), source + " snapshot");
    if (snapshot.q.size() != t.q().size()) throw FieldError(source, "snapshot.q_rad", "wrong number of joint positions");
    snapshot.time_s = t.time_s();
    t.Reset(snapshot);
    return {true, "", 0};
  }
  throw FieldError(source, "type", "unknown action \"" + type + "\"");
}

}  // namespace pushtamp::record
