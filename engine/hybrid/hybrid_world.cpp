#include "engine/hybrid/hybrid_world.h"

namespace pushtamp::hybrid {

HybridWorld HybridWorld::Default(const pusher::RewardConfig& reward) {
  HybridWorld w;
  w.model = std::make_shared<const robot::RobotModel>(robot::RobotModel::LoadDefault());
  const motion::MotionConfig motion = motion::DefaultMotionConfig();
  w.solver = std::make_unique<tamp::Solver>(*w.model, tamp::BinPickingFiles::LoadDefault(), tamp::DefaultTampConfig(), motion);
  w.oracle = std::make_unique<pusher::PushOracle>(w.model, push::DefaultPushConfig(), motion,
                                                  perception::DefaultObservationConfig(), *w.solver, reward);
  return w;
}

}  // namespace pushtamp::hybrid
