#pragma once
/// The evaluation of people detection and tracking on a simulated scenario (`percept eval --people`):
/// the whole pipeline runs (deterministic), and
///  - each camera's detections are scored against the people it sees (precision, recall): a
///    person counts when the camera sees at least min_visible_joints of their joints, the head
///    among them, with depth measured there (not beyond the sensor's range); people seen less
///    are "don't care";
///  - the master's people tracks are scored by CLEAR MOT on the floor position at every frame of
///    the reference camera (people seen by no camera in the last 0.3 s are don't care).
#include "percept/eval/Metrics.hpp"
#include "percept/pipeline/Pipeline.hpp"
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace percept::eval {

struct PeopleExperimentConfig {
    std::filesystem::path scenario;
    double duration_s = 0;                ///< 0: the scenario's own
    pipeline::PipelineConfig pipeline;    ///< deterministic is forced on; people detection on
    double match_m = 0.5;                 ///< detection/track to person distance on the floor
    int min_visible_joints = 8;
    std::size_t reference_camera = 0;
};

struct DetectionCounts {
    std::size_t tp = 0, fp = 0, fn = 0, frames = 0;
    double Precision() const { return tp + fp ? double(tp) / double(tp + fp) : 0; }
    double Recall() const { return tp + fn ? double(tp) / double(tp + fn) : 0; }
    void operator+=(const DetectionCounts& o) {
        tp += o.tp, fp += o.fp, fn += o.fn, frames += o.frames;
    }
};

struct PeopleExperimentResult {
    std::string scenario_name;
    double duration_s = 0;
    bool dark = false;                    ///< no color: the classifier used IR
    std::vector<std::string> cameras;
    std::vector<DetectionCounts> per_camera;
    DetectionCounts all;
    ClearMot mot;
    double detect_seconds = 0;            ///< clouds + detection over all nodes
    std::size_t frames = 0;
    std::size_t tracks_confirmed = 0;
    pipeline::RunStats run;
};

PeopleExperimentResult RunPeopleExperiment(const PeopleExperimentConfig& config,
                                           const std::function<void(const std::string&)>& progress = {});

/// Markdown: one summary row per result (precision, recall, MOTA, MOTP, ID switches), and a
/// per-camera table of each.
std::string PeopleMarkdownReport(const std::vector<PeopleExperimentResult>& results);

}  // namespace percept::eval
