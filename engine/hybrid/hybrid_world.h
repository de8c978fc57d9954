#pragma once

// the default robot, solver and push oracle a hybrid run needs, loaded from assets/config
#include <memory>
#include <string>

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
  // the same with this solver configuration
  static HybridWorld WithTamp(const tamp::TampConfig& tamp, const pusher::RewardConfig& reward = {});
  // for a run that observes the scene as `observe` says ("truth" or "depth"): planning on depth
  // estimates, the solver's clearances grow by the estimator's planning clearance
  static HybridWorld Observing(const std::string& observe, const pusher::RewardConfig& reward = {});
  // the same with the solver's settings from a file ("" = assets/config/tamp.json)
  static HybridWorld Observing(const std::string& observe, const std::filesystem::path& tamp_config,
                               const pusher::RewardConfig& reward = {});
};

// a solver configuration for planning on estimated poses: the finger and grasp-sweep clearances
// grow by clearance_m (the estimator's error), so a cube that stands that far from where it was
// seen still clears
tamp::TampConfig WithPerceptionClearance(tamp::TampConfig config, double clearance_m, double lift_press_clearance_m = 0.0);

}  // namespace pushtamp::hybrid
