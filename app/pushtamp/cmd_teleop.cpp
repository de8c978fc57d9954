// pushtamp teleop: a scripted teleoperation session on a scene (one json action per line, see
// engine/record/action.h), optionally recorded to a ros bag
#include <cstdio>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"
#include "engine/record/default_actions.h"
#include "engine/record/recorder.h"
#include "engine/scene/scene_json.h"
#include "engine/teleop/teleop_script.h"

namespace pushtamp::app {

namespace {

struct TeleopArgs {
  std::string scene, script, record, out;
  bool observe = false, json = false;
};

void Run(const TeleopArgs& a) {
  const robot::RobotModel model = robot::RobotModel::LoadDefault();
  const scene::Scene scene = scene::LoadScene(a.scene);
  const std::vector<teleop::ScriptLine> script = teleop::ReadScript(a.script);
  // every action's fields checked before any runs (errors name script:line), so a bad line leaves
  // no half-made recording; what needs the world is checked as each action runs
  for (const auto& [line, action] : script) {
    record::ParseAction(action, a.script + ":" + std::to_string(line), static_cast<int>(model.arm.size()));
  }
  record::DefaultActions actions(model);
  teleop::Teleop t(model, scene);
  std::unique_ptr<record::Recorder> recorder;
  if (!a.record.empty()) {
    recorder = std::make_unique<record::Recorder>(a.record, t, actions.context(),
                                                  a.observe ? actions.observe() : record::ObserveFn());
  }
  nlohmann::json refused = nlohmann::json::array();
  for (const auto& [line, action] : script) {
    const std::string source = a.script + ":" + std::to_string(line);
    teleop::MoveResult r;
    if (!recorder) {
      r = record::Apply(t, action, source, actions.context());
    } else {
      // the recorder's errors name its action number; the script's line is added
      try {
        r = recorder->Apply(action);
      } catch (const Error& e) {
        throw Error(source + ": " + e.what());
      }
    }
    if (!r.ok) refused.push_back({{"line", line}, {"action", action}, {"reason", r.reason}});
  }
  if (recorder) recorder->Close();
  if (!a.out.empty()) scene::SaveScene(t.Scene(), a.out);
  const Eigen::Vector3d p = t.ToolPose().translation();
  nlohmann::json q = nlohmann::json::array();
  for (int i = 0; i < t.q().size(); ++i) q.push_back(t.q()[i]);
  const nlohmann::json j = {{"scene", a.scene},
                            {"steps", static_cast<int>(script.size())},
                            {"refused", refused},
                            {"held", t.held() ? nlohmann::json(t.held()->block) : nlohmann::json(nullptr)},
                            {"tool_p_m", {p.x(), p.y(), p.z()}},
                            {"q_rad", q},
                            {"simulated_s", t.time_s()},
                            {"record", a.record.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.record)}};
  PrintResult(a.json, j, [&] {
    std::printf("%s: %zu action(s), %zu refused, tool at (%.3f, %.3f, %.3f) m, %.2f s simulated%s%s\n", a.scene.c_str(),
                script.size(), refused.size(), p.x(), p.y(), p.z(), t.time_s(), a.record.empty() ? "" : ", recorded to ",
                a.record.c_str());
    for (const auto& r : refused) std::printf("  line %d refused: %s\n", r["line"].get<int>(), r["reason"].get<std::string>().c_str());
  });
}

}  // namespace

void RegisterTeleopCommand(CLI::App& app) {
  auto args = std::make_shared<TeleopArgs>();
  CLI::App* cmd = app.add_subcommand("teleop", "a scripted teleoperation session (jogs, gripper, grasp, pushes), optionally recorded");
  cmd->add_option("scene", args->scene, "scene json")->required();
  cmd->add_option("--script", args->script, "one json action per line (engine/record/action.h)")->required();
  cmd->add_option("--record", args->record, "record the session to this ros bag");
  cmd->add_flag("--observe", args->observe, "record the binary observations too (renders headless)");
  cmd->add_option("--out", args->out, "write the final scene here");
  cmd->add_flag("--json", args->json, "print one json object");
  cmd->callback([args] { Run(*args); });
}

}  // namespace pushtamp::app
