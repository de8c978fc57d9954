#include "engine/pusher/start_sampler.h"

#include <algorithm>

#include "engine/common/error.h"

namespace pushtamp::pusher {

namespace {

// a uniform double in [0, 1) from the top 53 bits (the same on every standard library)
double Unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

StartSampler::StartSampler(std::vector<StartSource> sources, std::vector<std::pair<size_t, size_t>> dataset_ranges)
    : sources_(std::move(sources)), ranges_(std::move(dataset_ranges)) {
  if (sources_.empty()) throw Error("start sampler: no source of start scenes");
  ranges_.resize(sources_.size());
  for (size_t i = 0; i < sources_.size(); ++i) {
    if (sources_[i].generator.empty() && ranges_[i].second <= ranges_[i].first) {
      throw Error(sources_[i].field + ": the dataset holds no scene");
    }
    if (!sources_[i].generator.empty() && sources_[i].blocks.empty()) {
      throw Error(sources_[i].field + ": a generator source needs a cube count");
    }
  }
}

std::vector<double> StartSampler::Shares(double progress) const {
  progress = std::clamp(progress, 0.0, 1.0);
  std::vector<double> w;
  double total = 0;
  for (const StartSource& s : sources_) {
    w.push_back(std::max(0.0, s.WeightAt(progress)));
    total += w.back();
  }
  if (!(total > 0)) throw Error("start sampler: the weights sum to 0 at progress " + std::to_string(progress));
  for (double& x : w) x /= total;
  return w;
}

StartDraw StartSampler::Draw(std::mt19937_64& rng, double progress) const {
  StartDraw d;
  // one source needs no draw (so the older single-source forms draw as they always did)
  if (sources_.size() > 1) {
    const std::vector<double> shares = Shares(progress);
    const double u = Unit(rng);
    double cumulative = 0;
    d.source = -1;
    for (size_t i = 0; i < shares.size(); ++i) {
      cumulative += shares[i];
      if (shares[i] > 0) d.source = static_cast<int>(i);  // the last source with weight takes any rounding rest
      if (shares[i] > 0 && u < cumulative) break;
    }
  }
  const StartSource& s = sources_[static_cast<size_t>(d.source)];
  if (s.generator.empty()) {
    const auto [first, end] = ranges_[static_cast<size_t>(d.source)];
    std::uniform_int_distribution<size_t> pick(first, end - 1);
    d.scene = pick(rng);
    return d;
  }
  if (s.blocks.size() == 1) {
    d.blocks = s.blocks.front();
  } else {
    std::uniform_int_distribution<size_t> pick(0, s.blocks.size() - 1);
    d.blocks = s.blocks[pick(rng)];
  }
  // the older form: [0, 2^62); "starts": [2^32, 2^32 + 2^61), above every held-out seed
  d.seed = s.legacy_seeds ? rng() >> 2 : kFirstTrainingSeed + (rng() >> 3);
  return d;
}

}  // namespace pushtamp::pusher
