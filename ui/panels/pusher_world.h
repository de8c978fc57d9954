#pragma once

// what the pusher and hybrid panels' background jobs work with: the default robot, solver and
// push oracle (its own headless gl context, made current inside each call, so one worker thread
// at a time may use it) and a pusher. made on a worker thread (it loads files and the policy).
#include <memory>
#include <string>

#include "engine/hybrid/hybrid_world.h"
#include "engine/pusher/pusher.h"
#include "ui/pusher_view.h"

namespace pushtamp::ui {

struct PusherWorld {
  hybrid::HybridWorld world;
  pusher::PusherGeometry geometry;
  std::unique_ptr<pusher::Pusher> pusher;
  std::string description;  // "learned: assets/models/pusher-5cubes.pt"
};

// throws pushtamp::Error for an unknown kind or an unusable policy file
std::shared_ptr<PusherWorld> MakePusherWorld(const std::string& kind, const std::string& policy);

inline PushCells CellsOf(const push::PushAction& a) { return PushCells{a.sx, a.sy, a.ex, a.ey}; }
inline push::PushAction ActionOf(const PushCells& c) { return push::PushAction{c.sx, c.sy, c.ex, c.ey}; }
Proposal ProposalFrom(const pusher::PushProposal& p);

}  // namespace pushtamp::ui
