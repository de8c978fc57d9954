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
  try {
    record::ReadBag(path);
  } catch (const Error& e) {
    // the rejection must name the bag
    if (std::string(e.what()).find(path.string()) == std::string::npos) {
      std::fprintf(stderr, "fuzz: a bag's error does not name the file: %s\n", e.what());
      std::abort();
    }
    static const bool verbose = std::getenv("PUSHTAMP_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "fuzz: rejected: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: a %s escaped ReadBag: %s\n", typeid(e).name(), e.what());
    std::abort();
  }
  return 0;
}
