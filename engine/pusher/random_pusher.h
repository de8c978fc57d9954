#pragma once

#include "engine/pusher/pusher.h"

namespace pushtamp::pusher {

// uniform over the grid: every start cell and every end cell alike (the floor of any pusher)
class RandomPusher : public Pusher {
 public:
  explicit RandomPusher(const push::PushGrid& grid, uint64_t seed = 1) : grid_(grid), rng_(seed) {}
  std::string name() const override { return "random"; }
  std::vector<PushProposal> Propose(const cv::Mat& objects, int k) override;
  push::PushAction Choose(const cv::Mat& objects, std::mt19937_64& rng,
                          const std::vector<push::PushAction>& avoid = {}) override;

 private:
  push::PushGrid grid_;
  std::mt19937_64 rng_;  // for Propose, which takes no generator
};

}  // namespace pushtamp::pusher
