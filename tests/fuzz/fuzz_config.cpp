// the config json files: the first byte picks the loader, the rest is the file
#include <cstdint>
#include <string>

#include "engine/motion/motion_config.h"
#include "engine/push/push_config.h"
#include "engine/robot/robot_model.h"
#include "engine/rl/config.h"
#include "engine/scene/scene_generators.h"
#include "tests/fuzz/fuzz_support.h"
#include "ui/studio_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  if (size == 0) return 0;
  const auto path = fuzz::WriteInput(fuzz::Text(data + 1, size - 1), ".json");
  switch (data[0] % 6) {
    case 0: fuzz::Load([&] { motion::LoadMotionConfig(path); }); break;
    case 1: fuzz::Load([&] { push::LoadPushConfig(path); }); break;
    case 2: fuzz::Load([&] { ui::LoadStudioConfig(path); }); break;
    case 3: fuzz::Load([&] { scene::LoadGeneratorConfig(path); }); break;
    case 4: fuzz::Load([&] { rl::LoadTrainConfig(path.string()); }); break;
    default: fuzz::Load([&] { robot::RobotModel::Load(path); }); break;
  }
  return 0;
}
