// the config json files: the first byte picks the loader, the rest is the file
#include <cstdint>
#include <memory>
#include <string>

#include "engine/motion/motion_config.h"
#include "engine/perception/cube_estimator.h"
#include "engine/perception/depth_image.h"
#include "engine/perception/observer.h"
#include "engine/push/push_config.h"
#include "engine/pusher/push_env_config.h"
#include "engine/rl/cartpole.h"
#include "engine/rl/config.h"
#include "engine/robot/robot_model.h"
#include "engine/ros/ros_config.h"
#include "engine/scene/demo_config.h"
#include "engine/scene/scene_generators.h"
#include "engine/tamp/tamp_config.h"
#include "tests/fuzz/fuzz_support.h"
#include "ui/studio_config.h"

namespace {

// pusher.json: the rl config with the push env's block, read as train-pusher reads it
// (engine/pusher/training.cpp). the env itself (datasets, the solver) is not built here: the
// factory that LoadTrainConfig calls once to check the parameters makes a cart-pole instead.
void RegisterPushEnvParser() {
  static const bool registered = [] {
    pushtamp::rl::RegisterEnvMaker("push", [](const nlohmann::json& params, const std::string& source) {
      pushtamp::pusher::ParsePushEnvConfig(params, source);
      return pushtamp::rl::EnvFactory([] { return std::make_unique<pushtamp::rl::CartPole>(pushtamp::rl::CartPoleParams{}); });
    });
    return true;
  }();
  (void)registered;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  if (size == 0) return 0;
  RegisterPushEnvParser();
  const auto path = fuzz::WriteInput(fuzz::Text(data + 1, size - 1), ".json");
  switch (data[0] % 12) {
    case 0: fuzz::Load([&] { motion::LoadMotionConfig(path); }); break;
    case 1: fuzz::Load([&] { push::LoadPushConfig(path); }); break;
    case 2: fuzz::Load([&] { ui::LoadStudioConfig(path); }); break;
    case 3: fuzz::Load([&] { scene::LoadGeneratorConfig(path); }); break;
    // assets/config/rl/*.json and pusher.json (the push env registered above)
    case 4: fuzz::Load([&] { rl::LoadTrainConfig(path.string()); }); break;
    case 5: fuzz::Load([&] { robot::RobotModel::Load(path); }); break;
    case 6: fuzz::Load([&] { tamp::LoadTampConfig(path); }); break;
    case 7: fuzz::Load([&] { scene::LoadDemoConfig(path); }); break;
    case 8: fuzz::Load([&] { ros_bridge::LoadRosConfig(path); }); break;
    case 9: fuzz::Load([&] { perception::LoadObservationConfig(path); }); break;
    case 10: fuzz::Load([&] { perception::LoadDepthNoiseConfig(path); }); break;
    default: fuzz::Load([&] { perception::LoadCubeEstimatorConfig(path, 0.05); }); break;
  }
  return 0;
}
