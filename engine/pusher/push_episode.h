#pragma once

// one pusher episode as a stepping object: initialize(scene) asks the solver first; each step()
// asks the pusher for a push, executes it in bullet and asks the solver again. SOLVED = the scene
// was made solvable (or was at once), FAILED = max_pushes pushed without that.
#include <random>
#include <vector>

#include "engine/common/step_status.h"
#include "engine/pusher/push_oracle.h"
#include "engine/pusher/pusher.h"

namespace pushtamp::pusher {

// one push of an episode, as the workstation and the reports show it
struct EpisodePush {
  push::PushAction action;
  bool valid = false, valid_i = false, valid_e = false, valid_c = false;
  std::string reason;  // why it was invalid (the first false flag's reason)
  bool scene_reset = false;
  bool transit_wall_capped = false;  // the transit was cut by the wall-clock safety cap (push::PushResult)
  bool solver_called = false;
  StepStatus solve_status = StepStatus::FAILED;
  float reward = 0.0F;
  cv::Mat objects_before, objects_after;  // CV_8U 0 / 1
  double push_s = 0.0, solve_s = 0.0;     // wall clock, for reports only
};

// the pushes to keep a pusher from: every push made so far in the run. an invalid push leaves the
// scene as it was (or puts it back), and a valid one that did not make the scene solvable often
// leaves an image the policy reads the same way, so a deterministic pusher would repeat either
// forever (seen: the learned pusher making one push ten times over a cube that barely moved)
class TriedPushes {
 public:
  void Record(const push::PushAction& action, bool /*valid*/) { tried_.push_back(action); }
  void Clear() { tried_.clear(); }
  const std::vector<push::PushAction>& avoid() const { return tried_; }

 private:
  std::vector<push::PushAction> tried_;
};

// the flags, reason, images and times of an executed push (the solver's fields left unset)
EpisodePush RecordPush(const push::PushResult& push);

class PushEpisode {
 public:
  PushEpisode(PushOracle& oracle, Pusher& pusher, int max_pushes, uint64_t seed);

  StepStatus initialize(const scene::Scene& scene);
  StepStatus step();
  // step() until not IN_PROGRESS
  StepStatus run();

  StepStatus status() const { return status_; }
  const scene::Scene& scene() const { return scene_; }
  const perception::Observation& observation() const { return observation_; }
  const std::vector<EpisodePush>& pushes() const { return pushes_; }
  int invalid_pushes() const;
  float episode_return() const;
  // the solver's last result on scene() (the plan when SOLVED)
  const tamp::SolveResult& last_solve() const { return last_solve_; }
  bool solvable_at_start() const { return solvable_at_start_; }

 private:
  PushOracle& oracle_;
  Pusher& pusher_;
  int max_pushes_;
  std::mt19937_64 rng_;
  StepStatus status_ = StepStatus::FAILED;
  bool initialized_ = false;
  bool solvable_at_start_ = false;
  scene::Scene scene_;
  perception::Observation observation_;
  std::vector<EpisodePush> pushes_;
  TriedPushes tried_;
  tamp::SolveResult last_solve_;
};

}  // namespace pushtamp::pusher
