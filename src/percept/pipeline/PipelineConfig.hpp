#pragma once
/// The configuration of the main job: camera nodes (2D pose, lifting) and the master (reorder,
/// fault handling, skeleton tracker), read from one YAML file (config/pipeline.yaml documents
/// every key).

#include "percept/detect/PeopleDetector.hpp"
#include "percept/pipeline/FaceReid.hpp"
#include "percept/track/PeopleTracker.hpp"
#include "percept/pose/Lifting.hpp"
#include "percept/pose/Oracle.hpp"
#include "percept/pose/MoveNet.hpp"
#include "percept/pose/PoseNet.hpp"
#include "percept/pose/Triangulation.hpp"
#include "percept/track/SkeletonTracker.hpp"

#include "percept/fusion/DepthSkeleton.hpp"

#include <filesystem>
#include <string>

namespace percept::pipeline {

struct PipelineConfig {
    /// The 2D pose estimator of every node: "oracle" (ground truth with an error model; needs a
    /// simulation or a recording with ground truth), "movenet" or "posenet" (CNNs on color images).
    std::string estimator = "oracle";
    pose::OracleConfig oracle;
    pose::PoseNetConfig posenet;
    pose::MoveNetConfig movenet;
    pose::LiftConfig lift;
    pose::TriangulationConfig triangulation;
    int min_joints = 4;  ///< a node drops lifted skeletons with fewer 3D joints

    /// People detection in every depth camera's cloud (detect module), tracked by the master's
    /// people tracker; works without light (depth, and IR for the classifier).
    bool people_detection = true;
    detect::PeopleDetectorConfig detector;
    /// Person classifier files (found in the model folders); color cameras use the first, depth
    /// + IR cameras the second. Empty: no classifier (every person-sized cluster is a person).
    std::string person_classifier_color = "percept/person_hog_color.yaml";
    std::string person_classifier_ir = "percept/person_hog_ir.yaml";
    track::PeopleTrackerConfig people_tracker;

    /// Where skeletons come from (docs/skeleton-depth.md): "rgb" (the 2D estimator, lifted with
    /// the depth), "depth" (the depth-only skeleton of every person the depth people detector
    /// finds, from each node's own depth image; no 2D estimator runs), or "both" (depth skeletons
    /// for the detected people no RGB skeleton covers: the dark, people the CNN misses).
    std::string skeleton_source = "rgb";
    std::string body_part_forest = "percept/body_parts_forest.bpf";  ///< in the model folders
    /// With source depth or both: nodes also send each person's points (beside the single-view
    /// skeleton) and the master fuses every camera's points of a person (ICP, frontal view, one
    /// virtual image: the multi-view skeleton at the depth level), giving its tracker the fused
    /// skeleton as one more measurement. One-process runs only (demo, run): `percept node` and
    /// `percept master` refuse it.
    bool depth_fuse = false;
    fusion::DepthSkeletonConfig depth_skeleton;

    track::SkeletonTrackerConfig tracker;
    /// What the outputs (tracks.jsonl) report of each joint: the UKF, or the alpha-beta filter.
    track::JointOutput joint_output = track::JointOutput::kUkf;
    double reorder_window_s = 0.1;   ///< the master holds inputs this long to sort them by stamp
    double camera_timeout_s = 1.0;   ///< a camera silent this long counts as stopped
    double max_stamp_jump_s = 5.0;   ///< a forward jump larger than this is counted and logged
    double rgb_sync_window_s = 0.05; ///< 2D views this close in time are triangulated together
    /// Two views' skeletons are one person when the rays of their shared joints pass closer
    /// than this (median over joints, metres; a person's body is ~0.3 m across, so other
    /// people's rays miss by more). Metric, so it holds for any image size and range.
    double rgb_association_gate_m = 0.15;

    /// Re-identification by face in the master (faces the nodes send; docs/reid.md).
    FaceReidConfig faces;

    bool deterministic = false;  ///< one thread, frames in order: identical runs (tests)
    int queue_depth = 4;         ///< frames waiting per camera node before the source waits
};

/// Reads a pipeline YAML file. Unknown keys and bad values are errors naming the file, line and
/// field. Keys absent keep the defaults above.
PipelineConfig LoadPipelineConfig(const std::filesystem::path& file);
/// The same from text (`source` names it in errors).
PipelineConfig ParsePipelineConfig(const std::string& text, const std::string& source);

/// `config` as a pipeline YAML file, every key with its value and one line of documentation
/// (config/pipeline.yaml is this of the defaults; `percept config show`).
std::string PipelineConfigYaml(const PipelineConfig& config);
/// Every key's default, allowed values and meaning in Markdown (docs/config.md; `percept config
/// reference`). Both come from the one table of keys in PipelineConfig.cpp.
std::string PipelineConfigReference();

}  // namespace percept::pipeline
