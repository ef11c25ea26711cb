#pragma once
/// The master's multi-view skeleton tracker (seed thesis Sec. 4.2.3, Algorithm 3): skeletons
/// from any camera, at any time, are moved to the world frame; each skeleton is compared with
/// every track by the squared Mahalanobis distance of their centroids under the covariance of
/// the track's centroid (chest) filter. Where the seed takes the chest joint, or a mean of its
/// neighbours when the chest is missing, percept takes the mean of the joints the skeleton and
/// the track both have: cameras often see only part of a person, and a partial skeleton's
/// fallback centroid lies far from the track's chest (that made duplicate tracks in the
/// simulated office). The Hungarian algorithm assigns, a chi-square gate rejects; matched
/// tracks update one unscented Kalman filter per joint (missing joints only predict);
/// unmatched skeletons start tentative tracks, confirmed after `confirm_hits`; tracks unseen
/// for `timeout_s` are removed, so memory stays bounded.
///
/// Inputs must come in stamp order (see ReorderBuffer); an input older than the newest
/// processed one is dropped and counted, never applied backwards.

#include "percept/core/Track.hpp"
#include "percept/track/Filters.hpp"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <optional>
#include <vector>

namespace percept::track {

struct SkeletonTrackerConfig {
    double gate_chi2 = 25.9;         ///< chi-square, 3 degrees of freedom, p = 0.99999
    int confirm_hits = 3;            ///< detections before a track is reported
    double timeout_s = 1.0;          ///< a confirmed track unseen this long is removed
    double tentative_timeout_s = 0.3;  ///< likewise for a tentative one
    double default_joint_sigma_m = 0.03;  ///< when a joint comes without a usable covariance
    MotionModelConfig centroid_motion{2.0, 1.0};
    UkfConfig joint_filter{{8.0, 1.0}, 1.0, 2.0, 0.0};  ///< limbs accelerate more than the body
};

struct SkeletonTrackerStats {
    std::size_t inputs = 0, skeletons = 0;
    std::size_t late_inputs = 0;          ///< older than the newest processed: dropped
    std::size_t empty_skeletons = 0;      ///< no valid joint: ignored
    std::size_t invalid_joints = 0;       ///< NaN or infinite joints: ignored
    std::size_t tracks_created = 0, tracks_removed = 0;
};

class SkeletonTracker {
public:
    explicit SkeletonTracker(const SkeletonTrackerConfig& config = {});

    /// Processes one camera's skeletons (camera frame; `out.T_world_cam` moves them).
    void Process(const NodeOutput& out);
    /// The confirmed tracks as of the last input, skeletons in the world frame.
    std::vector<Track> Tracks() const;
    const SkeletonTrackerStats& stats() const { return stats_; }
    std::size_t size() const { return tracks_.size(); }

private:
    struct JointState {
        std::optional<UnscentedKalmanFilter> filter;
        Stamp last_ns = 0;
    };
    struct TrackState {
        std::int64_t id;
        KalmanFilter centroid;
        std::array<JointState, kNumJoints> joints;
        Stamp first_ns, last_ns, filter_ns;
        int hits = 1;
        bool confirmed = false;
    };

    void Start(const Skeleton3D& s, const Eigen::Vector3d& centroid, Stamp t);
    void UpdateTrack(TrackState& track, const Skeleton3D& s, const Eigen::Vector3d& centroid, Stamp t);
    Eigen::Matrix3d JointCovariance(const Joint3D& j) const;

    SkeletonTrackerConfig config_;
    std::vector<TrackState> tracks_;
    std::int64_t next_id_ = 1;
    Stamp newest_ns_ = 0;
    bool any_ = false;
    SkeletonTrackerStats stats_;
};

/// The centroid of a skeleton: its chest joint, else the mean of the valid shoulders and hips,
/// else the mean of all valid joints; nullopt without any.
std::optional<Eigen::Vector3d> Centroid(const Skeleton3D& s);

/// Orders inputs from asynchronous cameras: holds each for `window_s` and releases them in stamp
/// order; an input older than one already released is late, dropped and counted; an exact
/// duplicate (same camera and stamp) is dropped and counted.
class ReorderBuffer {
public:
    explicit ReorderBuffer(double window_s = 0.1) : window_ns_(static_cast<Stamp>(window_s * 1e9)) {}
    void Push(NodeOutput out);
    /// Outputs whose stamp is at least `window_s` older than the newest pushed, in stamp order.
    std::vector<NodeOutput> PopReady();
    /// Everything still held, in stamp order (at the end of a run).
    std::vector<NodeOutput> Flush();
    std::size_t late() const { return late_; }
    std::size_t duplicates() const { return duplicates_; }

private:
    Stamp window_ns_;
    std::multimap<Stamp, NodeOutput> held_;
    Stamp newest_ = 0, released_ = 0;
    bool any_released_ = false;
    std::map<std::string, Stamp> last_by_camera_;  // newest stamp accepted per camera
    std::size_t late_ = 0, duplicates_ = 0;
};

}  // namespace percept::track
