// pushtamp: the command-line entry point. subcommands live in cmd_*.cpp.
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/pushtamp/cli_output.h"
#include "app/pushtamp/commands.h"
#include "engine/common/error.h"

int main(int argc, char** argv) {
  CLI::App app{"pushtamp: task-and-motion planning with a learned pusher for cluttered bin picking"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every subcommand");

  pushtamp::app::RegisterSceneCommand(app);
  pushtamp::app::RegisterSceneCensusCommand(app);
  pushtamp::app::RegisterKinematicsCommands(app);
  pushtamp::app::RegisterDemoCommand(app);
  pushtamp::app::RegisterPushCommand(app);
  pushtamp::app::RegisterRenderCommand(app);
  pushtamp::app::RegisterRlCommand(app);
  pushtamp::app::RegisterExportPolicyCommand(app);
  pushtamp::app::RegisterPlanCommand(app);
  pushtamp::app::RegisterSolveCommand(app);
  pushtamp::app::RegisterDatasetCommand(app);
  pushtamp::app::RegisterTrainPusherCommand(app);
  pushtamp::app::RegisterEvalPusherCommand(app);
  pushtamp::app::RegisterHybridCommand(app);
  pushtamp::app::RegisterEvaluateCommand(app);
  pushtamp::app::RegisterCheckVerdictsCommand(app);
  pushtamp::app::RegisterPerceiveCommand(app);
  pushtamp::app::RegisterTeleopCommand(app);
  pushtamp::app::RegisterReplayCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const pushtamp::app::ExitStatus& status) {
    return status.code;
  } catch (const pushtamp::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
