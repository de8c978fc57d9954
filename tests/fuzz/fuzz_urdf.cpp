// urdf robot descriptions (engine/robot: urdfdom's parser, then our kinematic tree)
#include <cstdint>
#include <string>

#include "engine/robot/kinematic_tree.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pushtamp;
  fuzz::Load([&] { robot::KinematicTree::FromUrdfString(fuzz::Text(data, size), "fuzz.urdf"); });
  return 0;
}
