// the scripts of `pushtamp teleop --script` (json lines): teleop::ReadScript, then
// record::ParseAction on every line as the cli checks them before running any (the fields of
// every action type; what needs a world, the moves and the executor's grid, is not run here).
// a rejection must name the script.
#include <cstdint>
#include <string>

#include "engine/common/error.h"
#include "engine/record/action_parse.h"
#include "engine/teleop/teleop_script.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  const std::string path = fuzz::WriteInput(fuzz::Text(data, size), ".jsonl").string();
  // the arm of the default robot (assets/robots/panda)
  constexpr int kArmJoints = 7;
  fuzz::LoadNamed(path, [&] {
    for (const teleop::ScriptLine& s : teleop::ReadScript(path)) {
      record::ParseAction(s.action, path + ":" + std::to_string(s.line), kArmJoints);
    }
  });
  return 0;
}
