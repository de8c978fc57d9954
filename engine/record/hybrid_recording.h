#pragma once

// a hybrid run recorded as it steps: each push the planner executed (an action with "home": its
// pushes start and end at the scene's start configuration, "by": "hybrid") and the plan's execution
// (execute_plan), each with the scene the planner was left with. header-only, so pushtamp_record
// does not link the hybrid planner (and libtorch): a user of this header links pushtamp_hybrid.
#include "engine/hybrid/hybrid_planner.h"
#include "engine/record/recorder.h"
#include "engine/tamp/execution.h"

namespace pushtamp::record {

class HybridRecording {
 public:
  // the recorder's teleop must start at the planner's start scene with the robot at its start
  // configuration: Recorder(path, Teleop(model, scene), ...)
  explicit HybridRecording(Recorder& recorder) : recorder_(recorder) {}
  // after each planner.step(): records what that step executed in bullet
  void AfterStep(const hybrid::HybridPlanner& planner);

 private:
  Recorder& recorder_;
  size_t pushes_ = 0;
  bool executed_ = false;
};

namespace internal {

inline teleop::Snapshot AtHome(const teleop::Teleop& t, const scene::Scene& scene) {
  const Eigen::VectorXd q_home =
      t.model().FullPositions(Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7), scene.robot.finger_m);
  return {scene, q_home, std::nullopt, t.time_s()};
}

}  // namespace internal

inline void HybridRecording::AfterStep(const hybrid::HybridPlanner& planner) {
  teleop::Teleop& t = recorder_.teleop();
  // a push step adds one push; the scene it left is the planner's true one (bullet's)
  while (pushes_ < planner.pushes().size()) {
    const pusher::EpisodePush& p = planner.pushes()[pushes_++];
    nlohmann::json action = PushAction(p.action, /*from_home=*/true);
    action["by"] = "hybrid";
    teleop::MoveResult r;
    r.ok = p.valid_i;
    r.reason = p.valid_i ? "" : p.reason;
    recorder_.RecordOutcome(action, r, internal::AtHome(t, planner.true_scene()));
  }
  if (!executed_ && planner.execution()) {
    executed_ = true;
    nlohmann::json action = ExecutePlanAction(planner.last_solve());
    action["by"] = "hybrid";
    const tamp::ExecutionResult& e = *planner.execution();
    teleop::MoveResult r;
    r.ok = e.succeeded();
    for (const std::string& s : e.problems) r.reason += (r.reason.empty() ? "" : "; ") + s;
    teleop::Snapshot after = internal::AtHome(t, planner.true_scene());
    after.q = planner.last_solve().home;
    recorder_.RecordOutcome(action, r, after);
  }
}

}  // namespace pushtamp::record
