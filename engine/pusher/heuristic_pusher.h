#pragma once

#include "engine/pusher/pusher.h"

namespace pushtamp::pusher {

// settings of the hand-written pusher (metres)
struct HeuristicOptions {
  double jam_gap_m = 0.025;        // pieces closer than this form a cluster (a finger needs ~2.2 cm)
  double start_gap_m = 0.022;      // tool centre behind the near face when the push starts
  double finger_front_m = 0.011;   // tool centre to the closed fingers' front face along the push
  double finger_half_width_m = 0.02;  // half the closed fingers' width across the push, with margin
  double wall_margin_m = 0.006;    // the descending fingers keep this from the inner walls
  std::vector<double> push_distances_m = {0.03, 0.05, 0.07};
  int directions = 16;             // push directions tried around each piece
  int min_piece_px = 15;           // smaller connected pieces are noise
};

// the jammed cluster's pieces pushed away from it: the object image is split into connected
// pieces; pieces closer than jam_gap_m are one cluster. for each piece of a cluster (and each
// piece near a wall), each direction and each push distance, the push starts behind the piece
// (where the image shows room for the fingers to come down) and moves it by that distance; it
// is scored by the clearance the moved piece then has to every other piece and to the walls
// (a finger needs about 2.2 cm), minus a small cost for distance. works on the image alone.
class HeuristicPusher : public Pusher {
 public:
  explicit HeuristicPusher(const PusherGeometry& geometry, HeuristicOptions options = {});
  std::string name() const override { return "heuristic"; }
  std::vector<PushProposal> Propose(const cv::Mat& objects, int k) override;
  // deterministic: the best proposal (or a push through the bin centre when there is none)
  push::PushAction Choose(const cv::Mat& objects, std::mt19937_64& rng,
                          const std::vector<push::PushAction>& avoid = {}) override;

 private:
  PusherGeometry geometry_;
  HeuristicOptions options_;
};

}  // namespace pushtamp::pusher
