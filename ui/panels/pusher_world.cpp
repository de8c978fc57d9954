#include "ui/panels/pusher_world.h"

namespace pushtamp::ui {

std::shared_ptr<PusherWorld> MakePusherWorld(const std::string& kind, const std::string& policy) {
  auto w = std::make_shared<PusherWorld>();
  w->world = hybrid::HybridWorld::Default();
  w->geometry = pusher::PusherGeometry::Default();
  pusher::PusherOptions options;
  options.kind = kind;
  options.policy = policy;
  w->pusher = pusher::MakePusher(options, w->geometry);
  w->description = kind == "learned" ? "learned: " + (policy.empty() ? pusher::DefaultPolicyPath() : policy) : kind;
  return w;
}

Proposal ProposalFrom(const pusher::PushProposal& p) {
  return Proposal{CellsOf(p.action), p.probability, p.value, p.why};
}

}  // namespace pushtamp::ui
