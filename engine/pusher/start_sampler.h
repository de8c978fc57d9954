#pragma once

// which start scene the push env begins an episode from: a source of the mix drawn by its weight
// at the training progress (a curriculum when weights change), then a scene of that source: a
// dataset's scene drawn evenly, or a generator's cube count drawn evenly and a seed. everything
// comes from the env's generator, so a seeded env draws the same starts.
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "engine/pusher/push_env_config.h"

namespace pushtamp::pusher {

struct StartDraw {
  int source = 0;      // index into the config's starts
  size_t scene = 0;    // a dataset source: index into the env's loaded scenes
  int blocks = 0;      // a generator source: the cube count
  uint64_t seed = 0;   // and the scene's seed
};

// the first seed of a "starts" generator's scenes; held-out and validation scenes (eval-pusher's
// 1000000.., 2000000..; evaluate's 0..; the datasets' 0..) are all below it
inline constexpr uint64_t kFirstTrainingSeed = uint64_t{1} << 32;

class StartSampler {
 public:
  // dataset_ranges[i]: the [first, end) scenes of source i in the env's scene list (ignored for
  // generator sources)
  StartSampler(std::vector<StartSource> sources, std::vector<std::pair<size_t, size_t>> dataset_ranges);

  // the mix at this training progress (0 at the start, 1 at the end)
  StartDraw Draw(std::mt19937_64& rng, double progress) const;
  // each source's share of the draws at this progress (the weights normalised)
  std::vector<double> Shares(double progress) const;
  const std::vector<StartSource>& sources() const { return sources_; }

 private:
  std::vector<StartSource> sources_;
  std::vector<std::pair<size_t, size_t>> ranges_;
};

}  // namespace pushtamp::pusher
