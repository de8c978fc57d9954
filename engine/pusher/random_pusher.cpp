#include "engine/pusher/random_pusher.h"

#include <algorithm>

namespace pushtamp::pusher {

push::PushAction RandomPusher::Choose(const cv::Mat&, std::mt19937_64& rng, const std::vector<push::PushAction>& avoid) {
  std::uniform_int_distribution<int> x(0, grid_.cells_x - 1), y(0, grid_.cells_y - 1);
  push::PushAction a;
  do {
    a.sx = x(rng);
    a.sy = y(rng);
    a.ex = x(rng);
    a.ey = y(rng);
  } while (std::find(avoid.begin(), avoid.end(), a) != avoid.end());
  return a;
}

std::vector<PushProposal> RandomPusher::Propose(const cv::Mat& objects, int k) {
  std::vector<PushProposal> out;
  const double cells = static_cast<double>(grid_.cells_x) * grid_.cells_y;
  const double p = 1.0 / (cells * cells);
  while (static_cast<int>(out.size()) < k) {
    const push::PushAction a = Choose(objects, rng_, {});
    if (std::any_of(out.begin(), out.end(), [&](const PushProposal& q) { return q.action == a; })) continue;
    out.push_back({a, p, p, std::nan(""), "uniform over the grid"});
  }
  return out;
}

}  // namespace pushtamp::pusher
