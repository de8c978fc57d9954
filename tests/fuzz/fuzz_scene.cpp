// scene json files (engine/scene/scene_json), through the path the cli and the studio use
#include <cstdint>
#include <string>

#include "engine/scene/scene_json.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  const auto path = fuzz::WriteInput(fuzz::Text(data, size), ".json");
  fuzz::Load([&] { scene::LoadScene(path); });
  return 0;
}
