// the studio's headless script files (ui/script_parse.cpp: docs/studio.md's actions and fields),
// through the path pushtamp-studio --script uses; the player (gl) is not built here
#include <cstdint>
#include <string>

#include "tests/fuzz/fuzz_support.h"
#include "ui/script.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  const auto path = fuzz::WriteInput(fuzz::Text(data, size), ".json");
  fuzz::Load([&] { ui::LoadScript(path); });
  return 0;
}
