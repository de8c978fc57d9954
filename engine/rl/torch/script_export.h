#pragma once

// the exported policy as a torchscript module whose forward(obs) returns each head's logits and
// the value (engine/rl/torch/script_export.cpp); nothing outside engine/rl/torch includes it
#include <string>

#include <torch/script.h>

#include "engine/rl/torch/actor_critic.h"

namespace pushtamp::rl::internal {

// the "format" attribute of a scripted export; older exports (parameters and architecture only,
// no forward) have none
inline constexpr const char* kScriptedPolicyFormat = "pushtamp-policy-torchscript-1";

// forward's torchscript source for this network: obs [batch, *obs_shape] (or [batch, obs size])
// float -> (logits of head 0, ..., logits of head d-1, value [batch])
std::string ForwardSource(ActorCriticImpl& net);

// the module: the network's parameters under their names, the attributes "format" and
// "architecture" (Policy::describe), and forward
torch::jit::Module ScriptPolicy(ActorCriticImpl& net, const std::string& architecture);

}  // namespace pushtamp::rl::internal
