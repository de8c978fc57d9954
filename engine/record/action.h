#pragma once

// the recorded actions: one json object per action, the form /pushtamp/actions carries and the
// studio's teleoperation panel sends. {"type": ...} and its fields:
//   jog_joint    {"joint": i (0-based arm joint), "delta_rad": d}
//   jog_tool     {"dp_m": [dx, dy, dz] (world), "dyaw_rad": d (about world z)}
//   move_arm     {"q_rad": [7 arm positions]}
//   gripper      {"finger_m": opening of each finger}
//   grasp, release
//   wait         {"steps": n}
//   push         {"cells": [sx, sy, ex, ey], "home": b}   (a manual push or an applied proposal; with
//                "home": true it starts and ends at the scene's start configuration, as the hybrid
//                planner's pushes do)
//   execute_plan {"plan": tamp::ToJson(plan, with_paths)} (a hybrid run's execution)
//   set_state    {"snapshot": teleop::ToJson(snapshot)}  (the scene replaced: loaded, generated, undone)
// every action may carry "by" (who chose it: "teleop", "pusher", "hybrid", "script"), which replay ignores.
#include <functional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/motion/motion_config.h"
#include "engine/push/push_config.h"
#include "engine/record/action_parse.h"
#include "engine/tamp/solver.h"
#include "engine/teleop/teleop.h"

namespace pushtamp::push {
class PushExecutor;
}  // namespace pushtamp::push

namespace pushtamp::record {

// what actions need beyond the teleop, made on first use: a push needs a gl context and an
// observer, an executed plan the motion config
struct ActionContext {
  std::function<push::PushExecutor&()> pusher;
  motion::MotionConfig motion;
};

nlohmann::json JogJointAction(int arm_joint, double delta_rad);
nlohmann::json JogToolAction(const Eigen::Vector3d& dp_W, double dyaw_rad);
nlohmann::json MoveArmAction(const Eigen::VectorXd& q_arm);
nlohmann::json GripperAction(double finger_m);
nlohmann::json GraspAction();
nlohmann::json ReleaseAction();
nlohmann::json WaitAction(int steps);
nlohmann::json PushAction(const push::PushAction& action, bool from_home = false);
nlohmann::json ExecutePlanAction(const tamp::SolveResult& plan);
nlohmann::json SetStateAction(const teleop::Snapshot& snapshot);

// applies one action (ParseAction, then the checks that need the world, then the move); a
// malformed action throws pushtamp::Error naming source and the field, an action the robot cannot
// do returns !ok with the reason
teleop::MoveResult Apply(teleop::Teleop& teleop, const nlohmann::json& action, const std::string& source,
                         ActionContext& context);

}  // namespace pushtamp::record
