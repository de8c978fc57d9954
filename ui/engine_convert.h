#pragma once

// engine results as the studio's own types (compiled in with engine/push and engine/tamp)
#include "engine/push/push_executor.h"
#include "engine/robot/robot_model.h"
#include "engine/tamp/execution.h"
#include "engine/tamp/solver.h"
#include "ui/plan_backend.h"
#include "ui/push_backend.h"

namespace pushtamp::ui {

// flags with their reasons, images, the scene after, the trajectory
PushOutcome PushOutcomeFrom(const push::PushResult& result);
// the plan's actions with full-robot trajectories (empty when not solved; summary says why)
Plan PlanFromSolveResult(const tamp::SolveResult& result, const robot::RobotModel& robot);
// the execution's trace, status and failure ("<failure> in <phase> at <t> s"); no frames when it
// was run without a trace
ExecutedRun ExecutedRunFrom(const tamp::ExecutionResult& result);

}  // namespace pushtamp::ui
