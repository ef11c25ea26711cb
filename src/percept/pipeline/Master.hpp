#pragma once
/// The master of the main job: it takes every camera node's output, in whatever order and at
/// whatever rate they arrive, checks it, puts it in stamp order (ReorderBuffer), triangulates
/// the 2D skeletons of cameras without depth (each instant once, when all its views are in or
/// the sync window has passed), and feeds the multi-view skeleton tracker.
///
/// Faults never stop it: an unknown camera, a stamp that goes backwards or repeats, a stamp
/// that jumps, a camera that stops or comes back, NaN joints, empty outputs, skeletons with no
/// joint — each is counted in MasterStats and logged once per cause (rate-limited).

#include "percept/core/Camera.hpp"
#include "percept/core/Track.hpp"
#include "percept/fusion/DepthSkeleton.hpp"
#include "percept/fusion/FrontalView.hpp"
#include "percept/pipeline/PipelineConfig.hpp"
#include "percept/track/PeopleTracker.hpp"
#include "percept/track/SkeletonTracker.hpp"

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace percept::pipeline {

struct MasterStats {
    std::size_t received = 0;          ///< outputs pushed
    std::size_t processed = 0;         ///< outputs given to the tracker
    std::size_t unknown_camera = 0;    ///< camera id not in the network: dropped
    std::size_t duplicates = 0;        ///< the same camera and stamp again: dropped
    std::size_t late = 0;              ///< older than what was already processed: dropped
    std::size_t stamp_jumps = 0;       ///< a camera's stamp jumped forward by > max_stamp_jump_s
    std::size_t camera_stops = 0;      ///< a camera silent for > camera_timeout_s
    std::size_t camera_restarts = 0;   ///< ... that came back
    std::size_t empty_outputs = 0;     ///< outputs with no skeleton
    std::size_t nan_joints = 0;        ///< joints with non-finite positions: made invalid
    std::size_t empty_skeletons = 0;   ///< skeletons without any valid joint: ignored
    std::size_t triangulated = 0;      ///< skeletons made from 2D views of cameras without depth
    std::size_t instants_triangulated = 0;  ///< instants of 2D views grouped and triangulated (once each)
    std::size_t tracker_errors = 0;    ///< inputs the tracker threw on (logged): skipped, the run goes on
    std::size_t people_detections = 0; ///< person detections given to the people tracker
    // skeleton.fuse: the multi-view skeleton at the depth level
    std::size_t depth_instants = 0;    ///< instants of depth cameras' person clouds fused
    std::size_t fused_people = 0;      ///< groups of person clouds (people) fused
    std::size_t fused_skeletons = 0;   ///< ... that gave a skeleton
    std::size_t fused_single_view = 0; ///< ... of those, seen by one camera only
    std::size_t fused_failed = 0;      ///< ... that did not (too few points or joints, not one person)
};

class Master {
public:
    /// Called after each output has gone through the tracker (in stamp order); for cameras
    /// without depth, once the output's instant has been triangulated and tracked, for each of
    /// the instant's outputs in arrival order.
    using Callback = std::function<void(const NodeOutput&, const track::SkeletonTracker&)>;

    Master(const NetworkInfo& network, const PipelineConfig& config, Callback on_processed = {});

    /// Takes one node output. Thread-compatible (one caller at a time).
    void Push(NodeOutput out);
    /// Processes everything still held (at the end of a run).
    void Finish();
    /// At the end of a run, with faces.save_gallery: writes the identities to the gallery
    /// (FaceReid::SaveGallery; failures are logged and counted, not thrown).
    void SaveFaceGallery();

    /// The skeleton tracks, with stable_id and name where face re-identification gave one.
    std::vector<Track> Tracks(const track::TrackOutputOptions& options = {}) const;
    /// Face re-identification, when enabled (config.faces.enabled).
    const FaceReid* face_reid() const { return faces_ ? &*faces_ : nullptr; }
    const track::SkeletonTracker& tracker() const { return tracker_; }
    /// The people tracker's confirmed tracks (id, floor position, height, velocity, age,
    /// confidence) predicted to `now_ns`.
    std::vector<Track> PeopleTracks(Stamp now_ns) const { return people_.Tracks(now_ns); }
    const track::PeopleTracker& people_tracker() const { return people_; }
    const MasterStats& stats() const { return stats_; }
    /// The world-frame skeletons of the last triangulated instant (cameras without depth).
    const std::vector<Skeleton3D>& last_triangulated() const { return last_triangulated_; }

private:
    struct CameraState {
        Stamp last_ns = 0;
        bool seen = false, stopped = false;
    };
    void Process(NodeOutput out);
    void CheckStopped(Stamp now);
    // Whether `out` starts a later instant than `instant`: its camera is in already, or it comes
    // more than rgb_sync_window_s after the instant's first output.
    bool EndsInstant(const std::vector<NodeOutput>& instant, const NodeOutput& out) const;
    // Whether every live camera with depth (`depth`) or without has an output in `instant`.
    bool InstantComplete(const std::vector<NodeOutput>& instant, bool depth) const;
    void AddToInstant(NodeOutput out);
    void FlushInstant();
    void AddToDepthInstant(NodeOutput out);
    void FlushDepthInstant();
    // The tracker on `out`, then face re-identification on its faces and, for a triangulated
    // instant, on those of `views_outputs` (the instant's 2D outputs).
    void FeedTracker(const NodeOutput& out, const std::vector<std::vector<track::BearingView>>* views = nullptr,
                     const std::vector<NodeOutput>* views_outputs = nullptr);

    NetworkInfo network_;
    PipelineConfig config_;
    Callback on_processed_;
    track::ReorderBuffer reorder_;
    track::SkeletonTracker tracker_;
    track::PeopleTracker people_;
    std::optional<FaceReid> faces_;
    std::map<std::string, CameraState> cameras_;
    std::vector<NodeOutput> instant_;  // the 2D outputs of the instant being gathered, one per camera
    std::vector<NodeOutput> depth_instant_;  // skeleton.fuse: the person clouds' outputs of one instant
    std::shared_ptr<const fusion::DepthSkeletonEstimator> fuser_;
    std::vector<fusion::FacingMemory> fused_facing_;  // the fused people of the previous instant
    std::vector<Skeleton3D> last_triangulated_;
    MasterStats stats_;
    Stamp newest_ns_ = 0;
};

}  // namespace percept::pipeline
