#pragma once
// The percept subcommands. Each Add*Command registers its options on the CLI11 app and sets
// `run` to the function that executes it; that function returns the process exit code.

#include "View.hpp"

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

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
void AddViewCommand(CLI::App& app, Runner& run);
void AddSkeletonCommand(CLI::App& app, Runner& run);
void AddConfigCommand(CLI::App& app, Runner& run);
/// `percept view --recording DIR`: the main job on the recording, watched live in the viewer.
int RunRecordingView(const std::string& recording, const ViewFlags& view);

/// `percept demo --network`: the scenario's camera network as one `percept node` process per
/// camera and a `percept master`, on this machine over DDS loopback (NetworkCommands.cpp).
struct NetworkDemo {
    std::string scenario, config, estimator, out;
    double duration_s = 0;
    int domain = 0;
    bool quiet = false;
    ViewFlags view;  ///< --view: the master serves the viewer
};
int RunNetworkDemo(const NetworkDemo& demo);

/// `percept eval --skeleton-depth` (SkeletonCommand.cpp).
struct SkeletonDepthEvalOptions {
    std::vector<std::string> scenarios = {"office-4cam", "dark-2cam", "single-person-2kinect1", "solo-2kinect1"};
    std::string forest, out;
    double duration_s = 0, step_s = 0.5;
    int stride = 1;
    bool camera_counts = true;
};
int RunSkeletonDepthEval(const SkeletonDepthEvalOptions& options);

}  // namespace percept::apps

namespace percept::apps {

/// Number checks for options, with short messages ("--duration: must be a number >= 0, got -1";
/// CLI11's own print the whole of DBL_MAX).
CLI::Validator NonNegative();
CLI::Validator Positive();
/// A duration in seconds: 0 (the command's documented default: the whole scenario, until Ctrl-C)
/// up to 10 h (the simulator's bound on a scenario).
CLI::Validator Seconds();

}  // namespace percept::apps
