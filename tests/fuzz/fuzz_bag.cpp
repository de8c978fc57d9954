// demo bags (engine/record/bag.cpp's ReadBag through debian's librosbag): a corrupt bag gives a
// pushtamp::Error naming the file. librosbag itself is not instrumented (only its use here is),
// so what it does wrong inside shows as a crash or an allocation report, not an asan report.
#include <cstdint>
#include <string>

#include "engine/record/bag.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  const auto path = fuzz::WriteInput(fuzz::Text(data, size), ".bag");
  // the rejection must name the bag
  fuzz::LoadNamed(path.string(), [&] { record::ReadBag(path); });
  return 0;
}
