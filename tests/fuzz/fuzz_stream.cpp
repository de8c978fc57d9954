// pddlstream stream files (engine/tamp/stream: the parser only), checked against the bin-picking
// domain
#include <cstdint>
#include <string>

#include "engine/pddl/parser.h"
#include "engine/tamp/stream.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  static const pddl::Domain domain = pddl::ParseDomainFile(PUSHTAMP_ASSETS_DIR "/pddl/bin_picking/domain.pddl");
  fuzz::Load([&] {
    const tamp::StreamFile s = tamp::ParseStreams(fuzz::Text(data, size), "fuzz-stream.pddl");
    tamp::CheckStreams(s, domain);
  });
  return 0;
}
