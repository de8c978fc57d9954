// pushtamp replay: re-runs a demo recording's actions from its start state and checks every
// recorded snapshot is reproduced
#include <cstdio>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/record/default_actions.h"
#include "engine/record/replay.h"

namespace pushtamp::app {

namespace {

struct ReplayArgs {
  std::string bag;
  double position_tolerance_m = 1e-6;
  bool json = false;
};

void Run(const ReplayArgs& a) {
  const robot::RobotModel model = robot::RobotModel::LoadDefault();
  record::DefaultActions actions(model);
  record::ReplayOptions options;
  options.position_tolerance_m = a.position_tolerance_m;
  const record::Recording recording = record::ReadRecording(a.bag, model);
  record::Player player(recording, model, actions.context(), options);
  StepStatus s = player.initialize();
  while (s == StepStatus::IN_PROGRESS) s = player.step();
  const record::ReplayReport& r = player.report();
  nlohmann::json j = r.ToJson();
  j["joint_states"] = recording.joint_states;
  j["observations"] = recording.observations;
  nlohmann::json types = nlohmann::json::object();
  for (const nlohmann::json& step : recording.actions) {
    const std::string t = step["action"].value("type", std::string("?"));
    types[t] = types.value(t, 0) + 1;
  }
  j["actions"] = types;
  PrintResult(a.json, j, [&] {
    std::printf("%s: %d of %d step(s) replayed, %s", a.bag.c_str(), r.steps, r.total_steps,
                r.reproduced ? "every snapshot reproduced" : "NOT reproduced");
    if (!r.reproduced) std::printf(" (%d mismatch(es), first at step %d: %s)", r.mismatches, r.first_mismatch, r.first_mismatch_what.c_str());
    std::printf("; largest differences %.3g m, %.3g rad, %.3g rad (joints)\n", r.max_position_error_m,
                r.max_rotation_error_rad, r.max_joint_error_rad);
  });
  if (!r.reproduced) throw ExitStatus{1};
}

}  // namespace

void RegisterReplayCommand(CLI::App& app) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand("replay", "re-run a demo recording (ros bag) and check every recorded snapshot is reproduced");
  cmd->add_option("bag", args->bag, "the recording (.bag)")->required();
  cmd->add_option("--position-tolerance", args->position_tolerance_m, "metres a block may differ from its recorded pose")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
