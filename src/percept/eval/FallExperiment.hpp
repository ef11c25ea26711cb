#pragma once
/// Scores of the fallen-person detector (seed thesis Sec. 6.3): per stage on held-out frames
/// (Tables 6.4-6.6) and whole robot patrols (Table 6.7).
#include "percept/eval/Metrics.hpp"
#include "percept/fall/MapVerifier.hpp"
#include "percept/fall/MultiViewValidator.hpp"
#include "percept/train/FallData.hpp"
#include "percept/train/FallTraining.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace percept::eval {

/// Per-stage scores on a set of frames.
struct FallStageScores {
    BinaryCounts classifier1, classifier2, single_view, single_view_map, baseline;
    std::size_t frames = 0, lying_seen = 0;
    /// Why single-view misses happened: no cluster of positive patches near the person, the
    /// nearest one dropped as dense in negatives, or rejected by classifier 2.
    std::size_t miss_no_cluster = 0, miss_dense = 0, miss_rejected = 0;
    /// The scores of two sets of frames together (every count is per frame).
    FallStageScores& operator+=(const FallStageScores& o);
};

/// Classifier 1 on labelled patches; classifier 2 on labelled clusters; single view: per frame
/// every candidate cluster is a sample (accepted and within match_m of a seen lying person: TP;
/// accepted elsewhere or a second time: FP; rejected near nobody: TN) and every seen lying
/// person without an accepted cluster is a FN; +map: accepted clusters the map rejects become
/// negatives; the baseline is scored like the single view on its own candidates.
FallStageScores EvaluateFall(const std::vector<train::FallFrame>& frames, const train::FallModels& models,
                             const fall::FallDetectorConfig& detector, const fall::MapVerifier* map,
                             const train::FallTrainingConfig& config);

/// Progress of a long run: `in_place` messages update one line (frames generated), the others
/// are lines of their own.
using FallProgress = std::function<void(const std::string& message, bool in_place)>;

/// Generated lying-pose frames of several scene families, `n` scenes of each from `seed`.
std::vector<train::FallFrame> MakeFallFrames(const std::vector<train::SceneFamily>& families, std::uint64_t seed,
                                             int n, const train::FallDataConfig& data, const FallProgress& progress = {});

/// One split of `percept fall eval` (seed Sec. 6.3): train on `train_family` (scenes
/// first_seed...) and the negatives family (half as many), test on `test_family` (scenes
/// test_seed...), the single view + map stage with each test room's own map.
struct FallSplitConfig {
    train::SceneFamily train_family = train::SceneFamily::kOpen;
    train::SceneFamily test_family = train::SceneFamily::kCluttered;
    std::uint64_t first_seed = 1, test_seed = 1001;
    int scenes = 60, test_scenes = 30;
    train::FallDataConfig data;          ///< views; its detector is the training's
    train::FallTrainingConfig training;  ///< its detector is also the test's
};
struct FallSplitResult {
    train::FallTrainingStats training;
    train::FallModels models;
    FallStageScores scores;
};
/// Throws percept::Error when the test scenes overlap the training scenes.
FallSplitResult RunFallSplit(const FallSplitConfig& config, const FallProgress& progress = {});

/// Markdown: the per-stage table with the single-view misses; a split's section (heading,
/// training summary, table); the mean F0.5 over splits; one patrol's table row and its header.
std::string FallStageTable(const FallStageScores& scores);
std::string FallSplitMarkdown(int split_number, const FallSplitConfig& config, const FallSplitResult& result);
std::string FallMeanMarkdown(const std::vector<FallStageScores>& splits);

/// A whole patrol of a robot scenario (Table 6.7).
struct PatrolResult {
    std::string scenario;
    std::size_t frames = 0, detections = 0, map_rejected = 0;
    std::size_t lying = 0;          ///< lying people in the scenario
    std::size_t found_once = 0;     ///< lying people reported exactly once
    std::size_t found_twice = 0;    ///< reported more than once
    std::size_t false_positives = 0;
    std::vector<fall::ConfirmedFall> reports;
    double mean_detect_ms = 0;
    fall::FallStageTimes mean_times;  ///< per stage, mean over the frames
};

struct PatrolConfig {
    int frame_step = 2;        ///< process every n-th frame of the robot camera
    double duration_s = 0;     ///< 0: the scenario's
    double match_m = 1.0;
    fall::FallDetectorConfig detector;
    fall::ValidatorConfig validator;
    fall::MapVerifierConfig map;
    bool use_map = true;
    /// The robot's pose in the map: true: localized against the map (exact in the simulator, as
    /// a robot running map-based localization with a few cm of error); false: its odometry,
    /// whose drift (1 % of the distance on home-patrol) grows without bound over a patrol.
    bool localized = true;
};

/// Patrol k (from 0) of a robot scenario: seed + k (sensor noise, timing) and the patrol started
/// at waypoint 3k, so the robot sees each place at other times and from other sides.
sim::Scenario PatrolVariant(sim::Scenario s, int k);

/// Runs the robot camera of `scenario` through detector, map verification (the scene's map, the
/// robot's odometry pose) and the multi-view validator (every period_s of simulated time).
PatrolResult RunFallPatrol(sim::Scenario scenario, const train::FallModels& models, const PatrolConfig& config,
                           const std::function<void(const std::string&)>& progress = {});
/// A recorded patrol (`percept fall --recording`): every camera with depth, each camera's
/// every frame_step-th frame, through the detector, the recording's map (when it has one and
/// use_map) and the multi-view validator. Frames are in the world frame with the floor at z = 0.
struct RecordingPatrolConfig {
    int frame_step = 2;  ///< counted per camera
    bool use_map = true;
    fall::FallDetectorConfig detector;
};
struct RecordingPatrolResult {
    std::size_t frames = 0, frames_read = 0, detections = 0, map_rejected = 0;
    std::map<std::string, std::size_t> frames_per_camera;  ///< processed
    std::vector<fall::ConfirmedFall> reports;              ///< every confirmed fallen person
};
/// `on_report` sees each confirmation as it happens. Throws percept::Error for an unreadable
/// recording.
RecordingPatrolResult RunFallRecording(const std::filesystem::path& recording, const train::FallModels& models,
                                       const RecordingPatrolConfig& config,
                                       const std::function<void(const fall::ConfirmedFall&)>& on_report = {});

/// The patrols' table header and one patrol's row.
std::string PatrolTableHeader();
std::string PatrolRowMarkdown(int patrol_number, const PatrolResult& result);

}  // namespace percept::eval
