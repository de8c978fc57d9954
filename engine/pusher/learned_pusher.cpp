#include "engine/pusher/learned_pusher.h"

#include <algorithm>
#include <filesystem>

#include "engine/common/error.h"
#include "engine/pusher/push_oracle.h"
#include "engine/rl/policy.h"
#include "engine/rl/ppo.h"

namespace pushtamp::pusher {

namespace {

std::string Shape(const std::vector<int64_t>& v) {
  std::string s;
  for (int64_t x : v) s += (s.empty() ? "" : " x ") + std::to_string(x);
  return s;
}

}  // namespace

LearnedPusher::LearnedPusher(const std::string& policy_path, const PusherGeometry& geometry, bool sample)
    : path_(policy_path), sample_(sample) {
  if (!std::filesystem::exists(policy_path)) throw FileError(policy_path, "no such policy file");
  policy_ = rl::LoadExportedPolicy(policy_path);
  const std::vector<int64_t> obs = {1, geometry.object_grid.rows, geometry.object_grid.cols};
  const std::vector<int> nvec = {geometry.push_grid.cells_x, geometry.push_grid.cells_y, geometry.push_grid.cells_x,
                                 geometry.push_grid.cells_y};
  if (policy_->obs_spec().shape != obs) {
    throw FileError(policy_path, "the policy takes " + Shape(policy_->obs_spec().shape) + " observations, the pusher gives " +
                                     Shape(obs));
  }
  if (policy_->action_spec().nvec != nvec) {
    std::vector<int64_t> got(policy_->action_spec().nvec.begin(), policy_->action_spec().nvec.end());
    std::vector<int64_t> want(nvec.begin(), nvec.end());
    throw FileError(policy_path, "the policy's actions are " + Shape(got) + ", the push grid's are " + Shape(want));
  }
}

LearnedPusher::~LearnedPusher() = default;

std::vector<float> LearnedPusher::Input(const cv::Mat& objects) const {
  const std::vector<int64_t>& shape = policy_->obs_spec().shape;
  if (objects.type() != CV_8U || objects.rows != shape[1] || objects.cols != shape[2]) {
    throw Error("learned pusher: expected a " + std::to_string(shape[1]) + " x " + std::to_string(shape[2]) +
                " CV_8U object image");
  }
  std::vector<float> in(static_cast<size_t>(policy_->obs_spec().size()));
  ObjectsToFloats(objects, in.data());
  return in;
}

std::vector<PushProposal> LearnedPusher::Propose(const cv::Mat& objects, int k) {
  const std::vector<float> in = Input(objects);
  const std::vector<float> probs = policy_->probabilities(in.data(), nullptr);
  float value = 0;
  policy_->values(in.data(), 1, &value);
  const std::vector<int>& nvec = policy_->action_spec().nvec;
  // the k most likely choices of each head; the k best combinations are among their products
  std::vector<std::vector<std::pair<double, int>>> top(nvec.size());
  size_t offset = 0;
  for (size_t d = 0; d < nvec.size(); ++d) {
    for (int i = 0; i < nvec[d]; ++i) top[d].push_back({probs[offset + static_cast<size_t>(i)], i});
    offset += static_cast<size_t>(nvec[d]);
    const size_t keep = std::min<size_t>(static_cast<size_t>(std::max(k, 1)), top[d].size());
    std::partial_sort(top[d].begin(), top[d].begin() + static_cast<std::ptrdiff_t>(keep), top[d].end(),
                      [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
    top[d].resize(keep);
  }
  std::vector<PushProposal> all;
  for (const auto& a : top[0]) {
    for (const auto& b : top[1]) {
      for (const auto& c : top[2]) {
        for (const auto& d : top[3]) {
          PushProposal p;
          p.action = {a.second, b.second, c.second, d.second};
          p.probability = p.score = a.first * b.first * c.first * d.first;
          p.value = value;
          all.push_back(p);
        }
      }
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const PushProposal& x, const PushProposal& y) { return x.score > y.score; });
  if (static_cast<int>(all.size()) > k) all.resize(static_cast<size_t>(std::max(k, 0)));
  return all;
}

push::PushAction LearnedPusher::Choose(const cv::Mat& objects, std::mt19937_64& rng,
                                       const std::vector<push::PushAction>& avoid) {
  auto avoided = [&](const push::PushAction& a) { return std::find(avoid.begin(), avoid.end(), a) != avoid.end(); };
  if (sample_) {
    // draws until one is new (a few hundred at most; then the most likely new one)
    const std::vector<float> in = Input(objects);
    for (int draw = 0; draw < 256; ++draw) {
      int a[4];
      policy_->act(in.data(), nullptr, 1, rng, false, a, nullptr, nullptr);
      const push::PushAction action{a[0], a[1], a[2], a[3]};
      if (!avoided(action)) return action;
    }
  }
  for (const PushProposal& p : Propose(objects, static_cast<int>(avoid.size()) + 1)) {
    if (!avoided(p.action)) return p.action;
  }
  throw Error("learned pusher: no push left to propose");
}

}  // namespace pushtamp::pusher
