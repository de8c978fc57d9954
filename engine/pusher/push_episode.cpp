#include "engine/pusher/push_episode.h"

#include "engine/common/error.h"

namespace pushtamp::pusher {

PushEpisode::PushEpisode(PushOracle& oracle, Pusher& pusher, int max_pushes, uint64_t seed)
    : oracle_(oracle), pusher_(pusher), max_pushes_(max_pushes), rng_(seed) {
  if (max_pushes < 0) throw Error("push episode: max_pushes must be >= 0");
}

StepStatus PushEpisode::initialize(const scene::Scene& scene) {
  scene_ = scene;
  pushes_.clear();
  tried_.Clear();
  observation_ = oracle_.Observe(scene_);
  last_solve_ = oracle_.Solve(scene_);
  solvable_at_start_ = last_solve_.solved();
  initialized_ = true;
  status_ = solvable_at_start_ ? StepStatus::SOLVED
            : max_pushes_ == 0 ? StepStatus::FAILED
                               : StepStatus::IN_PROGRESS;
  return status_;
}

StepStatus PushEpisode::step() {
  if (!initialized_) throw Error("push episode: step() before initialize()");
  if (status_ != StepStatus::IN_PROGRESS) return status_;
  const push::PushAction action = pusher_.Choose(observation_.objects, rng_, tried_.avoid());
  const PushOutcome out = oracle_.Push(scene_, action, &observation_);
  EpisodePush p = RecordPush(out.push);
  p.solver_called = out.solver_called;
  p.solve_status = out.solve.status;
  p.reward = out.reward;
  p.solve_s = out.solve.stats.total_s;
  pushes_.push_back(std::move(p));
  scene_ = out.push.scene_after;
  tried_.Record(action, out.push.valid());
  observation_ = out.push.observation_after;
  if (out.solver_called) last_solve_ = out.solve;
  if (out.solvable) return status_ = StepStatus::SOLVED;
  if (static_cast<int>(pushes_.size()) >= max_pushes_) return status_ = StepStatus::FAILED;
  return status_ = StepStatus::IN_PROGRESS;
}

EpisodePush RecordPush(const push::PushResult& push) {
  EpisodePush p;
  p.action = push.action;
  p.valid = push.valid();
  p.valid_i = push.valid_i;
  p.valid_e = push.valid_e;
  p.valid_c = push.valid_c;
  p.reason = !push.reason_i.empty() ? push.reason_i : !push.reason_e.empty() ? push.reason_e : push.reason_c;
  p.scene_reset = push.scene_reset;
  p.transit_wall_capped = push.transit_wall_capped;
  p.objects_before = push.objects_before;
  p.objects_after = push.objects_after;
  p.push_s = push.plan_s + push.simulate_s + push.observe_s;
  return p;
}

StepStatus PushEpisode::run() {
  while (step() == StepStatus::IN_PROGRESS) {
  }
  return status_;
}

int PushEpisode::invalid_pushes() const {
  int n = 0;
  for (const EpisodePush& p : pushes_) n += p.valid ? 0 : 1;
  return n;
}

float PushEpisode::episode_return() const {
  float r = 0;
  for (const EpisodePush& p : pushes_) r += p.reward;
  return r;
}

}  // namespace pushtamp::pusher
