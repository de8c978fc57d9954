#include "engine/record/hybrid_recording.h"

namespace pushtamp::record {

namespace {

teleop::Snapshot AtHome(const teleop::Teleop& t, const scene::Scene& scene) {
  const Eigen::VectorXd q_home =
      t.model().FullPositions(Eigen::Map<const Eigen::VectorXd>(scene.robot.q_rad.data(), 7), scene.robot.finger_m);
  return {scene, q_home, std::nullopt, t.time_s()};
}

}  // namespace

void HybridRecording::AfterStep(const hybrid::HybridPlanner& planner) {
  teleop::Teleop& t = recorder_.teleop();
  // a push step adds one push; the scene it left is the planner's
  while (pushes_ < planner.pushes().size()) {
    const pusher::EpisodePush& p = planner.pushes()[pushes_++];
    nlohmann::json action = PushAction(p.action, /*from_home=*/true);
    action["by"] = "hybrid";
    teleop::MoveResult r;
    r.ok = p.valid_i;
    r.reason = p.valid_i ? "" : p.reason;
    recorder_.RecordOutcome(action, r, AtHome(t, planner.scene()));
  }
  if (!executed_ && planner.execution()) {
    executed_ = true;
    nlohmann::json action = ExecutePlanAction(planner.last_solve());
    action["by"] = "hybrid";
    const tamp::ExecutionResult& e = *planner.execution();
    teleop::MoveResult r;
    r.ok = e.all_on_plate() && e.problems.empty();
    for (const std::string& s : e.problems) r.reason += (r.reason.empty() ? "" : "; ") + s;
    teleop::Snapshot after = AtHome(t, planner.scene());
    after.q = planner.last_solve().home;
    recorder_.RecordOutcome(action, r, after);
  }
}

}  // namespace pushtamp::record
