#include "engine/hybrid/hybrid_world.h"

#include "engine/common/error.h"
#include "engine/perception/cube_estimator.h"

namespace pushtamp::hybrid {

HybridWorld HybridWorld::Default(const pusher::RewardConfig& reward) { return WithTamp(tamp::DefaultTampConfig(), reward); }

HybridWorld HybridWorld::WithTamp(const tamp::TampConfig& tamp, const pusher::RewardConfig& reward) {
  HybridWorld w;
  w.model = std::make_shared<const robot::RobotModel>(robot::RobotModel::LoadDefault());
  const motion::MotionConfig motion = motion::DefaultMotionConfig();
  w.solver = std::make_unique<tamp::Solver>(*w.model, tamp::BinPickingFiles::LoadDefault(), tamp, motion);
  w.oracle = std::make_unique<pusher::PushOracle>(w.model, push::DefaultPushConfig(), motion,
                                                  perception::DefaultObservationConfig(), *w.solver, reward);
  return w;
}

HybridWorld HybridWorld::Observing(const std::string& observe, const pusher::RewardConfig& reward) {
  return Observing(observe, std::filesystem::path(), reward);
}

HybridWorld HybridWorld::Observing(const std::string& observe, const std::filesystem::path& tamp_config,
                                   const pusher::RewardConfig& reward) {
  const tamp::TampConfig tamp = tamp_config.empty() ? tamp::DefaultTampConfig() : tamp::LoadTampConfig(tamp_config);
  if (observe == "truth") return WithTamp(tamp, reward);
  if (observe == "depth") {
    const perception::CubeEstimatorConfig estimator = perception::DefaultCubeEstimatorConfig();
    return WithTamp(WithPerceptionClearance(tamp, estimator.planning_clearance_m, estimator.lift_press_clearance_m), reward);
  }
  throw Error("hybrid: observe must be truth or depth, got '" + observe + "'");
}

tamp::TampConfig WithPerceptionClearance(tamp::TampConfig config, double clearance_m, double lift_press_clearance_m) {
  if (!(clearance_m >= 0.0) || !(lift_press_clearance_m >= 0.0)) throw Error("hybrid: a perception clearance must be >= 0");
  config.finger_clearance_m += clearance_m;
  config.grasp_sweep_clearance_m += clearance_m;
  // the lift rule, where it is on: estimated gaps may be touching cubes
  if (config.lift_press_gap_m > 0.0) {
    config.lift_press_gap_m += lift_press_clearance_m;
    config.peel_distance_m += lift_press_clearance_m;
  }
  return config;
}

}  // namespace pushtamp::hybrid
