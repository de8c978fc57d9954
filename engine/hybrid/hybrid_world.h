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
  // the oracle's tau_s is the reward's (the hybrid planner gives its solves the budget left instead)
  static HybridWorld Default(double tau_s = 1.0);
};

}  // namespace pushtamp::hybrid
