// pushtamp export-policy: an exported policy (either format) rewritten as the torchscript module
// whose forward(obs) returns each head's logits and the value (docs/rl.md), checked against the
// c++ policy on random observations. exits 1 when the check fails
#include <cstdio>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"
#include "engine/rl/export_check.h"
#include "engine/rl/ppo.h"

namespace pushtamp::app {

namespace {

struct ExportArgs {
  std::string in, out;
  int check = 16;
  unsigned long long seed = 1;
  double tolerance = 1e-5;
  bool json = false;
};

void Run(const ExportArgs& a) {
  // the policy as the c++ side rebuilds it from the input, before anything is written
  const std::unique_ptr<rl::Policy> policy = rl::LoadExportedPolicy(a.in);
  rl::ExportPolicyWeights(*policy, a.out);
  const std::vector<float> obs = rl::RandomObservations(policy->obs_spec(), a.check, a.seed);
  const rl::ExportCheck c = rl::CheckExport(*policy, a.out, obs, a.check);
  const bool passed = c.Passed(a.tolerance);
  const nlohmann::json result = {
      {"in", a.in},
      {"out", a.out},
      {"architecture", nlohmann::json::parse(policy->describe())},
      {"parameters", policy->num_parameters()},
      {"checked_observations", c.observations},
      {"seed", a.seed},
      {"max_logit_diff_scripted", c.max_logit_diff_scripted},
      {"max_value_diff_scripted", c.max_value_diff_scripted},
      {"max_logit_diff_reloaded", c.max_logit_diff_reloaded},
      {"max_value_diff_reloaded", c.max_value_diff_reloaded},
      {"greedy_actions_differing", c.greedy_actions_differing},
      {"tolerance", a.tolerance},
      {"passed", passed},
  };
  PrintResult(a.json, result, [&] {
    std::printf("%s -> %s: torchscript module with forward(obs) -> (logits per head..., value), %lld parameters\n",
                a.in.c_str(), a.out.c_str(), static_cast<long long>(policy->num_parameters()));
    std::printf("  on %d random observations: its forward differs from the c++ policy by at most %.3g (logits), "
                "%.3g (value)\n", c.observations, c.max_logit_diff_scripted, c.max_value_diff_scripted);
    std::printf("  the policy rebuilt from it: %.3g (logits), %.3g (value); greedy actions differing: %d\n",
                c.max_logit_diff_reloaded, c.max_value_diff_reloaded, c.greedy_actions_differing);
    std::printf("  %s (tolerance %.1g)\n", passed ? "passed" : "FAILED", a.tolerance);
  });
  if (!passed) throw ExitStatus{1};
}

}  // namespace

void RegisterExportPolicyCommand(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export-policy", "rewrite an exported policy (policy.pt, either format) as a torchscript module with forward(obs)");
  cmd->add_option("policy", args->in, "the exported policy to read (e.g. assets/models/pusher-5cubes.pt)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "where to write the torchscript module (may be the input: written atomically)")
      ->required();
  cmd->add_option("--check", args->check, "random observations to compare the written file on")->check(CLI::Range(1, 4096));
  cmd->add_option("--seed", args->seed, "seed of those observations");
  cmd->add_option("--tolerance", args->tolerance, "largest difference of the file's forward from the c++ policy")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
