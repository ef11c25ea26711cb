#pragma once
// The percept subcommands. Each Add*Command registers its options on the CLI11 app and sets
// `run` to the function that executes it; that function returns the process exit code.

#include <CLI/CLI.hpp>

#include <functional>

namespace percept::apps {

/// Exit codes of the percept command.
enum ExitCode : int { kOk = 0, kFailure = 1, kUsage = 2 };

using Runner = std::function<int()>;

void AddInfoCommand(CLI::App& app, Runner& run);
void AddRecordingCommand(CLI::App& app, Runner& run);
void AddSimCommand(CLI::App& app, Runner& run);
void AddCloudCommand(CLI::App& app, Runner& run);
void AddRecordCommand(CLI::App& app, Runner& run);
void AddPoseCommand(CLI::App& app, Runner& run);
void AddEvalCommand(CLI::App& app, Runner& run);
void AddDemoCommand(CLI::App& app, Runner& run);
void AddRunCommand(CLI::App& app, Runner& run);
void AddDetectCommand(CLI::App& app, Runner& run);
void AddTrainCommand(CLI::App& app, Runner& run);
void AddFallCommand(CLI::App& app, Runner& run);
void AddFacesCommand(CLI::App& app, Runner& run);
void AddCalibrateCommand(CLI::App& app, Runner& run);
void AddNodeCommand(CLI::App& app, Runner& run);
void AddMasterCommand(CLI::App& app, Runner& run);

}  // namespace percept::apps
