#pragma once

#include <CLI/CLI.hpp>

namespace pushtamp::app {

// each subcommand lives in its own cmd_*.cpp and adds itself to the app here
void RegisterSceneCommand(CLI::App& app);
void RegisterSceneCensusCommand(CLI::App& app);
void RegisterKinematicsCommands(CLI::App& app);
void RegisterDemoCommand(CLI::App& app);
void RegisterPushCommand(CLI::App& app);
void RegisterRenderCommand(CLI::App& app);
void RegisterRlCommand(CLI::App& app);
void RegisterExportPolicyCommand(CLI::App& app);
void RegisterPlanCommand(CLI::App& app);
void RegisterSolveCommand(CLI::App& app);
void RegisterDatasetCommand(CLI::App& app);
void RegisterTrainPusherCommand(CLI::App& app);
void RegisterEvalPusherCommand(CLI::App& app);
void RegisterHybridCommand(CLI::App& app);
void RegisterEvaluateCommand(CLI::App& app);
void RegisterCheckVerdictsCommand(CLI::App& app);
void RegisterPerceiveCommand(CLI::App& app);
void RegisterTeleopCommand(CLI::App& app);
void RegisterReplayCommand(CLI::App& app);

}  // namespace pushtamp::app
