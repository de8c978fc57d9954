#pragma once

#include <vector>

#include "engine/scene/scene.h"

namespace pushtamp::scene {

// whether a block stands on what is under it: the floor (z = floor_z_m) and the tops of the other
// blocks. a block stands when its centre (the centre of mass of a uniform box) lies above the convex
// hull of where it touches them, at least margin_m inside. a block that does not stand so is held
// up by something beside it (a neighbour it leans on, or one that keeps it from sliding off the
// block it overhangs).
struct SupportSettings {
  double floor_z_m = 0.0;
  // a corner this close to the floor or to a block's top touches it
  double contact_tolerance_m = 0.001;
  // the centre must lie this far inside the support polygon to stand
  double margin_m = 0.002;
  // a block beside this close (footprint gap) may be what holds a block up
  double touch_m = 0.002;
};

// true when blocks[index] stands on the floor and the blocks under it alone
bool StandsOnWhatIsUnderIt(const std::vector<Box>& blocks, int index, const SupportSettings& settings);

// the blocks that may hold blocks[index] up: empty when it stands on what is under it, else every
// block beside it (not under it) within settings.touch_m. picking one of them first may let it fall.
std::vector<int> HeldUpBy(const std::vector<Box>& blocks, int index, const SupportSettings& settings);

}  // namespace pushtamp::scene
