#include "engine/hybrid/hybrid_world.h"

namespace pushtamp::hybrid {

HybridWorld HybridWorld::Default(double tau_s) {
  HybridWorld w;
  w.model = std::make_shared<const robot::RobotModel>(robot::RobotModel::LoadDefault());
  const motion::MotionConfig motion = motion::DefaultMotionConfig();
  w.solver = std::make_unique<tamp::Solver>(*w.model, tamp::BinPickingFiles::LoadDefault(), tamp::DefaultTampConfig(), motion);
  pusher::RewardConfig reward;
  reward.tau_s = tau_s;
  w.oracle = std::make_unique<pusher::PushOracle>(w.model, push::DefaultPushConfig(), motion,
                                                  perception::DefaultObservationConfig(), *w.solver, reward);
  return w;
}

}  // namespace pushtamp::hybrid
