#pragma once

// a pusher proposes pushes from the binary object image alone: the learned policy, a random
// pusher and a hand-written heuristic share this interface (the hybrid planner, eval-pusher and
// the workstation take any of them)
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/perception/observation.h"
#include "engine/push/push_config.h"
#include "engine/scene/scene.h"

namespace pushtamp::pusher {

struct PushProposal {
  push::PushAction action;
  double probability = 0.0;       // the learned policy's; the others' own scores normalised to sum 1 over the list
  double score = 0.0;             // the pusher's own ranking number (learned: probability)
  double value = std::nan("");    // the learned policy's value of the observation (nan for the others)
  std::string why;                // the heuristic's reason, e.g. "block at (0.52, 0.03) away from its cluster"
};

class Pusher {
 public:
  virtual ~Pusher() = default;
  virtual std::string name() const = 0;
  // the k best pushes for this object image (CV_8U 0 / 1), best first, distinct
  virtual std::vector<PushProposal> Propose(const cv::Mat& objects, int k) = 0;
  // the push to execute now (the best one, or drawn from rng where the pusher samples), other than
  // those in `avoid` (pushes already tried on this same image: an invalid push leaves the image as
  // it was, and a deterministic pusher would repeat it forever)
  virtual push::PushAction Choose(const cv::Mat& objects, std::mt19937_64& rng,
                                  const std::vector<push::PushAction>& avoid = {}) = 0;
};

// the geometry a pusher needs: which world rectangle the image covers, and the push grid
struct PusherGeometry {
  perception::GridSpec object_grid;  // the object image's cells (engine/perception)
  push::PushGrid push_grid;
  scene::BinSpec bin;
  double block_edge_m = 0.05;
  // from the default configs (camera.json, push.json, scene_defaults.json)
  static PusherGeometry Default();
};

struct PusherOptions {
  std::string kind = "learned";  // learned | random | heuristic
  std::string policy;            // learned: the policy file ("" = assets/models/pusher-5cubes.pt)
  bool sample = false;           // learned: draw the push from the policy instead of taking the most likely
};

// throws pushtamp::Error for an unknown kind (naming the kinds) or an unusable policy file
std::unique_ptr<Pusher> MakePusher(const PusherOptions& options, const PusherGeometry& geometry);

// assets/models/pusher-5cubes.pt
std::string DefaultPolicyPath();

}  // namespace pushtamp::pusher
