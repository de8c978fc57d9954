#include "engine/rl/export_check.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/common/error.h"
#include "engine/rl/ppo.h"

namespace pushtamp::rl {

namespace {

double MaxDiff(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return INFINITY;
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(static_cast<double>(a[i]) - b[i]));
  return d;
}

}  // namespace

std::vector<float> RandomObservations(const ObsSpec& obs, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<float> out(static_cast<size_t>(n * obs.size()));
  if (obs.is_image()) {
    std::bernoulli_distribution on(0.2);
    for (float& v : out) v = on(rng) ? 1.0F : 0.0F;
  } else {
    std::uniform_real_distribution<float> u(-1.0F, 1.0F);
    for (float& v : out) v = u(rng);
  }
  return out;
}

std::vector<int> GreedyActions(const PolicyOutputs& out, int i) {
  int size = 0;
  for (int k : out.nvec) size += k;
  std::vector<int> actions;
  const float* row = out.logits.data() + static_cast<size_t>(i) * size;
  for (int k : out.nvec) {
    actions.push_back(static_cast<int>(std::max_element(row, row + k) - row));
    row += k;
  }
  return actions;
}

ExportCheck CheckExport(const Policy& policy, const std::filesystem::path& path, const std::vector<float>& obs, int n) {
  const int64_t size = policy.obs_spec().size();
  if (static_cast<int64_t>(obs.size()) != n * size) throw Error("export check: observations are not [n, obs size]");
  const PolicyOutputs want = policy.forward(obs.data(), n);
  const PolicyOutputs scripted = RunExportedForward(path, obs.data(), n, size);
  if (scripted.nvec != want.nvec) throw FileError(path.string(), "its forward's heads differ from the policy's");
  const std::unique_ptr<Policy> reloaded = LoadExportedPolicy(path);
  const PolicyOutputs again = reloaded->forward(obs.data(), n);
  ExportCheck c;
  c.observations = n;
  c.max_logit_diff_scripted = MaxDiff(want.logits, scripted.logits);
  c.max_value_diff_scripted = MaxDiff(want.values, scripted.values);
  c.max_logit_diff_reloaded = MaxDiff(want.logits, again.logits);
  c.max_value_diff_reloaded = MaxDiff(want.values, again.values);
  for (int i = 0; i < n; ++i) {
    const std::vector<int> a = GreedyActions(want, i);
    if (a != GreedyActions(scripted, i) || a != GreedyActions(again, i)) ++c.greedy_actions_differing;
  }
  return c;
}

}  // namespace pushtamp::rl
