#pragma once
/// The evaluation of the main job on a simulated scenario (`percept eval`): the scenario is
/// rendered once and every camera node's output kept; then the master runs on subsets of the
/// cameras (1, 2, 4, ...) and each run is scored, at every frame of the reference camera, for
/// the UKF tracker and, with the very same association, the baselines MAF_30, MAF_40 and the
/// per-frame average of single-view skeletons.

#include "percept/eval/Metrics.hpp"
#include "percept/pipeline/Pipeline.hpp"

#include <string>
#include <vector>

namespace percept::eval {

struct ExperimentConfig {
    std::filesystem::path scenario;          ///< scenario YAML
    double duration_s = 0;                   ///< 0: the scenario's own
    std::vector<int> camera_counts = {1, 2, 4};  ///< the first n cameras of the scenario
    std::vector<std::size_t> maf_windows = {30, 40};
    bool view_average = true;
    bool alpha_beta = true;  ///< the seed's alpha-beta filter per joint as another baseline
    pipeline::PipelineConfig pipeline;       ///< nodes and tracker (deterministic is forced on)
    EvalConfig eval;
    std::size_t reference_camera = 0;        ///< scored on this camera's frames and image
    /// Run the cameras as RGB-only (pipeline::ColorOnlySource): 2D skeletons triangulated by
    /// the master, the path of real RGB cameras; at least 2 cameras per setting.
    bool rgb_only = false;
    /// The command that makes the report, quoted in its header.
    std::string command = "percept eval --duration 0 --out docs/results.md";
};

struct MethodResult {
    std::string method;  ///< "UKF", "MAF_30", "MAF_40", "single-view average"
    int cameras = 0;
    JointErrors mpjpe_m, reprojection_px;
    ClearMot mot;
};

struct SettingStats {
    int cameras = 0;
    track::SkeletonTrackerStats tracker;
    pipeline::MasterStats master;
};

struct ExperimentResult {
    std::vector<MethodResult> results;
    std::vector<SettingStats> settings;  ///< the tracker's and master's counters per camera count
    std::size_t frames = 0;        ///< rendered camera frames
    double render_seconds = 0;     ///< simulation + nodes
    double master_seconds = 0;     ///< all master runs
    std::string scenario_name;
    double duration_s = 0;
};

/// Runs the whole experiment. `progress(stage)` reports what is being done.
ExperimentResult RunExperiment(const ExperimentConfig& config,
                               const std::function<void(const std::string&)>& progress = {});

/// The results as Markdown: a summary table (MPJPE, reprojection error, MOTA, MOTP, ID
/// switches per setting and method) and per-joint tables.
std::string MarkdownReport(const ExperimentResult& result, const ExperimentConfig& config);

}  // namespace percept::eval
