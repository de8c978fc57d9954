// demo recordings (record::ReadRecording: the bag through ReadBag, then the json of its info,
// action and scene messages), then record::ParseAction on every recorded action with the source
// the player gives it: what a replay reads before it moves the robot. a rejection must name the bag.
#include <cstdint>
#include <string>

#include "engine/common/error.h"
#include "engine/record/action_parse.h"
#include "engine/record/recording.h"
#include "engine/robot/robot_model.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  static const robot::RobotModel model = robot::RobotModel::LoadDefault();
  const auto path = fuzz::WriteInput(fuzz::Text(data, size), ".bag");
  fuzz::LoadNamed(path.string(), [&] {
    const record::Recording rec = record::ReadRecording(path, model);
    for (size_t k = 0; k < rec.actions.size(); ++k) {
      record::ParseAction(rec.actions[k].at("action"), rec.file + ": action " + std::to_string(k + 1),
                          static_cast<int>(model.arm.size()));
    }
  });
  return 0;
}
