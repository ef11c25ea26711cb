#pragma once
// The main job as `percept demo` and `percept run` do it: frames through the pipeline, and
// everything a user looks at afterwards written into one folder.

#include "percept/core/GroundTruth.hpp"
#include "percept/eval/Metrics.hpp"
#include "percept/pipeline/Pipeline.hpp"

#include "View.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace percept::apps {

struct JobOptions {
    std::filesystem::path out_dir;
    double track_rate_hz = 30;   ///< tracks.jsonl gets the tracks at most this often
    int snapshots = 3;           ///< moments drawn in snapshots.png (0: none)
    std::size_t reference_camera = 0;  ///< scored (when ground truth exists) on this camera
    bool quiet = false;          ///< no progress on stderr
    std::string name;            ///< what runs (scenario or recording), for metrics.json
    /// --view: serve the live viewer; the frames then come at the recorded speed (a watchable run).
    ViewFlags view;
};

/// The world ground truth at a true time (simulation clock), when the source has it.
using WorldTruth = eval::WorldTruthAt;

/// Runs `source` through the pipeline. Writes into out_dir: tracks.jsonl (one line per output
/// stamp: each reported track's id, confidence, floor position and world joints), metrics.json
/// (rates, node/master/tracker counters, and with ground truth MPJPE, reprojection error and
/// CLEAR MOT), top_view.png (trajectories seen from above; ground truth in grey) and
/// snapshots.png (a few frames of every camera with the fused skeletons reprojected).
/// Returns the process exit code.
int RunJob(pipeline::FrameSource& source, const pipeline::PipelineConfig& config, const JobOptions& options,
           const WorldTruth& world_truth);

}  // namespace percept::apps
