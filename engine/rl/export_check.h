#pragma once

// does an exported policy file compute what the c++ policy computes? its own torchscript forward
// (the one python's torch.jit.load runs) and the policy rebuilt from it, against a policy in
// memory, on the same observations (pushtamp export-policy, tests/rl)
#include <cstdint>
#include <filesystem>
#include <vector>

#include "engine/rl/policy.h"

namespace pushtamp::rl {

struct ExportCheck {
  int observations = 0;
  double max_logit_diff_scripted = 0.0;  // |file's forward - policy|, largest over every logit
  double max_value_diff_scripted = 0.0;
  double max_logit_diff_reloaded = 0.0;  // the policy LoadExportedPolicy rebuilds from the file
  double max_value_diff_reloaded = 0.0;
  int greedy_actions_differing = 0;  // observations whose most likely action (every head) differs, either way
  bool Passed(double tolerance) const {
    return max_logit_diff_scripted <= tolerance && max_value_diff_scripted <= tolerance &&
           max_logit_diff_reloaded == 0.0 && max_value_diff_reloaded == 0.0 && greedy_actions_differing == 0;
  }
};

// n observations of this shape, [n, size] floats: binary images (each pixel 1 with probability
// 0.2) for an image shape, uniform in [-1, 1] for a vector; the same seed gives the same ones
std::vector<float> RandomObservations(const ObsSpec& obs, int n, uint64_t seed);

// the file against `policy` on n observations ([n, obs size] floats)
ExportCheck CheckExport(const Policy& policy, const std::filesystem::path& path, const std::vector<float>& obs, int n);

// each head's most likely choice for observation i of forward's outputs
std::vector<int> GreedyActions(const PolicyOutputs& out, int i);

}  // namespace pushtamp::rl
