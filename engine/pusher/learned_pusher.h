#pragma once

#include <memory>

#include "engine/pusher/pusher.h"

namespace pushtamp::rl {
class Policy;
}

namespace pushtamp::pusher {

// the trained policy (an exported torchscript file, engine/rl): the probability of a push is the
// product of its four heads' probabilities; Propose enumerates the most likely combinations
class LearnedPusher : public Pusher {
 public:
  // throws pushtamp::Error naming the file when it is missing, unreadable, or made for another
  // observation or action shape than the geometry's
  LearnedPusher(const std::string& policy_path, const PusherGeometry& geometry, bool sample);
  ~LearnedPusher() override;
  std::string name() const override { return "learned"; }
  std::vector<PushProposal> Propose(const cv::Mat& objects, int k) override;
  push::PushAction Choose(const cv::Mat& objects, std::mt19937_64& rng,
                          const std::vector<push::PushAction>& avoid = {}) override;

  const rl::Policy& policy() const { return *policy_; }
  const std::string& path() const { return path_; }

 private:
  std::vector<float> Input(const cv::Mat& objects) const;

  std::string path_;
  std::unique_ptr<rl::Policy> policy_;
  bool sample_;
};

}  // namespace pushtamp::pusher
