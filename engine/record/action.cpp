#include "engine/record/action.h"

#include <cmath>

#include "engine/common/error.h"
#include "engine/push/push_executor.h"
#include "engine/tamp/execution.h"

namespace pushtamp::record {

namespace {

using nlohmann::json;

json Array(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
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

teleop::MoveResult Apply(teleop::Teleop& t, const json& action, const std::string& source, ActionContext& context) {
  const ParsedAction a = ParseAction(action, source, static_cast<int>(t.model().arm.size()));
  if (a.type == "jog_joint") return t.JogJoint(a.joint, a.delta_rad);
  if (a.type == "jog_tool") return t.JogTool(a.dp_W, a.dyaw_rad);
  if (a.type == "move_arm") return t.MoveArmTo(a.q_arm);
  if (a.type == "gripper") return t.SetGripper(a.finger_m);
  if (a.type == "grasp") return t.Grasp();
  if (a.type == "release") return t.Release();
  if (a.type == "wait") return t.Wait(a.steps);
  if (a.type == "push") {
    if (!context.pusher) throw FileError(source, "a push action needs a push executor (none was given)");
    push::PushExecutor& executor = context.pusher();
    try {
      push::CheckAction(executor.config().grid, a.cells);
    } catch (const Error& e) {
      throw FieldError(source, "cells", e.what());
    }
    if (!a.home) return t.Push(executor, a.cells);
    // the hybrid planner's pushes start and end at the scene's start configuration
    if (t.held()) return {false, "a cube is held: release it before pushing", 0};
    const scene::Scene scene = t.Scene();
    const Eigen::VectorXd q_home =
        t.model().FullPositions(Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7), scene.robot.finger_m);
    t.Reset({scene, q_home, std::nullopt, t.time_s()});
    const teleop::MoveResult out = t.Push(executor, a.cells);
    t.Reset({t.Scene(), q_home, std::nullopt, t.time_s()});
    return out;
  }
  if (a.type == "execute_plan") {
    const tamp::SolveResult& plan = a.plan;
    if (t.held()) return {false, "a cube is held: release it before executing a plan", 0};
    if (plan.home.size() != t.q().size()) throw FieldError(source, "plan.home", "wrong number of joint positions");
    const tamp::ExecutionResult e = tamp::ExecutePlan(t.model(), t.Scene(), plan, context.motion);
    teleop::MoveResult out;
    out.ok = e.succeeded();
    for (const std::string& p : e.problems) out.reason += (out.reason.empty() ? "" : "; ") + p;
    const double dt = t.world().options().time_step_s;
    out.steps = static_cast<int>(std::lround(e.simulated_s / dt));
    t.Reset({e.scene_after, plan.home, std::nullopt, t.time_s() + e.simulated_s});
    return out;
  }
  // set_state (ParseAction knows no other type)
  teleop::Snapshot snapshot = a.snapshot;
  if (snapshot.q.size() != t.q().size()) throw FieldError(source, "snapshot.q_rad", "wrong number of joint positions");
  snapshot.time_s = t.time_s();
  t.Reset(snapshot);
  return {true, "", 0};
}

}  // namespace pushtamp::record
