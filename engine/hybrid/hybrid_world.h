#pragma once

// the default robot, solver and push oracle a hybrid run needs, loaded from assets/config
#include <memory>

#include "engine/pusher/push_oracle.h"
#include "engine/tamp/solver.h"

namespace pushtamp::hybrid {

struct HybridWorld {
  std::shared_ptr<const robot::RobotModel> model;
  std::unique_ptr<tamp::Solver> solver;
  std::unique_ptr<pusher::PushOracle> oracle;
  // the oracle's reward (its tolerance judges pushes previewed on their own, as in training; the
  // hybrid planner gives its solves the budget left instead)
  static HybridWorld Default(const pusher::RewardConfig& reward = {});
};

}  // namespace pushtamp::hybrid
