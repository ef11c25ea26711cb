#pragma once
/// One camera node of the main job: a frame in, the people it sees out — 2D pose on the color
/// image, lifted to 3D with the depth (seed thesis Sec. 4.2.2), or 2D skeletons for the master
/// to triangulate when the camera has no depth.

#include "percept/core/Camera.hpp"
#include "percept/core/Frame.hpp"
#include "percept/core/GroundTruth.hpp"
#include "percept/core/Track.hpp"
#include "percept/detect/FrameDetector.hpp"
#include "percept/detect/PeopleDetector.hpp"
#include "percept/pipeline/PipelineConfig.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>

namespace percept::pipeline {

struct NodeStats {
    std::size_t frames = 0;
    std::size_t people_2d = 0, people_3d = 0;
    std::size_t dropped_few_joints = 0;  ///< lifted skeletons below min_joints
    std::size_t no_truth = 0;            ///< oracle frames without ground truth (no people reported)
    std::size_t no_image = 0;            ///< frames without the image the estimator needs
    std::size_t faces = 0;               ///< faces sent to the master (re-identification)
    double face_seconds = 0;             ///< of `seconds`: finding and describing real faces
    std::size_t faces_from_top = 0;      ///< of `faces`: found above a detected person's top (no head joints)
    // people detection
    std::size_t people_detected = 0;     ///< accepted detections
    std::size_t detect_no_depth = 0, detect_no_floor = 0, detect_clutter = 0;  ///< frames by status
    double detect_seconds = 0;           ///< of `seconds`: cloud + people detection
    // the depth-only skeleton (skeleton.source depth or both)
    std::size_t depth_skeletons = 0;      ///< sent to the master
    std::size_t depth_skeleton_failed = 0;  ///< detected people without one (too few points or joints, ...)
    std::size_t depth_skeleton_covered = 0;  ///< "both": people an RGB skeleton already covered
    std::size_t depth_person_clouds = 0;  ///< skeleton.fuse: person clouds sent for the master to fuse
    double depth_skeleton_seconds = 0;    ///< of `seconds`
    double seconds = 0;                  ///< time spent in Process
};

/// True when a color imager is registered to the depth imager: the same pose, and intrinsics
/// equal to the depth intrinsics scaled to the color size (aspect ratio, focal lengths within
/// 0.2 %, principal point within 1 px, the same distortion). Only then does a joint found in
/// the color image sit at the same scaled pixel of the depth image.
bool RegisteredToDepth(const Intrinsics& color, const Intrinsics& depth, const Isometry3d& T_cam_color);

/// The people detector a camera node runs on `camera` (which needs depth intrinsics): the
/// person classifier of config for the camera's image — color, else IR, none without either —
/// and config.detector. Throws percept::Error when the classifier file cannot be loaded.
detect::FrameDetector MakeFrameDetector(const CameraInfo& camera, const PipelineConfig& config);

/// One loaded body-part forest per file for all the nodes and the master of a process.
std::shared_ptr<const fusion::BodyPartForest> SharedBodyPartForest(const std::filesystem::path& file);

class CameraNode {
public:
    /// Throws percept::Error when the camera cannot be served: a color image that is not
    /// registered to the depth (percept lifts from registered color), no color stream for
    /// PoseNet, or a person classifier file that cannot be loaded.
    CameraNode(const CameraInfo& camera, const PipelineConfig& config, std::size_t camera_index);
    ~CameraNode();
    CameraNode(CameraNode&&) noexcept;

    /// Processes one frame. `truth` is required by the oracle estimator (a frame without it
    /// yields no people and is counted). Never throws on bad frame contents: an empty or
    /// missing image yields an output with no people, counted.
    NodeOutput Process(const Frame& frame, const CameraTruthFrame* truth);

    const NodeStats& stats() const { return stats_; }
    const CameraInfo& camera() const { return camera_; }

private:
    // Real faces in the head regions of `people_color` (color pixels); `lifted` maps each
    // person to its index in out.skeletons (-1: dropped), whose nose places the face. With
    // depth, also above the top of each detected person no skeleton's head covers (the seed's
    // 0.2 m square, Sec. 5.2.2), placed 0.1 m below the top.
    void FindRealFaces(const Frame& frame, const std::vector<Skeleton2D>& people_color, const std::vector<int>& lifted,
                       NodeOutput& out);
    void FindFacesAboveTops(const Frame& frame, NodeOutput& out);
    // The 2D people lifted with the frame's depth into out.skeletons; returns, per person, its
    // index there (-1: too few joints).
    std::vector<int> Lift(const Frame& frame, const std::vector<Skeleton2D>& people, const Intrinsics& image_k,
                          NodeOutput& out);
    // The depth people detector on the frame, into out.detections; then, with skeleton.source
    // depth or both, the depth-only skeletons of the detected people into out.skeletons.
    void Detect(const Frame& frame, NodeOutput& out);
    void DepthSkeletons(const Frame& frame, const detect::DetectResult& r, NodeOutput& out);
    struct Impl;
    CameraInfo camera_;
    PipelineConfig config_;
    std::unique_ptr<Impl> impl_;
    NodeStats stats_;
};

}  // namespace percept::pipeline
