#pragma once

namespace pushtamp {

// what one step() of a steppable algorithm reports (fast downward's convention): the pddl
// searches, the tamp solver, ppo training, the pusher episode and the hybrid planner all use it
enum class StepStatus { IN_PROGRESS, SOLVED, FAILED, TIMEOUT };

const char* ToString(StepStatus s);

}  // namespace pushtamp
