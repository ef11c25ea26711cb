#pragma once
/// The master's multi-view skeleton tracker (seed thesis Sec. 4.2.3, Algorithm 3): skeletons
/// from any camera, at any time, are moved to the world frame; each skeleton is compared with
/// every track by the squared Mahalanobis distance of their centroids under the covariance of
/// the track's centroid (chest) filter. Where the seed takes the chest joint, or a mean of its
/// neighbours when the chest is missing, percept takes the residual over the joints the
/// skeleton and the track both have (per axis, the median of measured − predicted, so one
/// wrong joint cannot pull it): cameras often see only part of a person, and a partial
/// skeleton's fallback centroid lies far from the track's chest (that made duplicate tracks in
/// the simulated office). The Hungarian algorithm assigns, a chi-square gate rejects (the
/// 3-dof quantile applied to that robust residual, whose distribution is only close to
/// chi-square); matched
/// tracks update one unscented Kalman filter per joint (missing joints only predict);
/// unmatched skeletons start tentative tracks, confirmed after `confirm_hits`; tracks unseen
/// for `timeout_s` are removed, so memory stays bounded.
///
/// Inputs must come in stamp order (see ReorderBuffer); an input older than the newest
/// processed one is dropped and counted, never applied backwards.

#include "percept/core/Camera.hpp"
#include "percept/core/Track.hpp"
#include "percept/track/AlphaBetaFilter.hpp"
#include "percept/track/KalmanFilter.hpp"
#include "percept/track/MovingAverageFilter.hpp"
#include "percept/track/ReorderBuffer.hpp"
#include "percept/track/UnscentedKalmanFilter.hpp"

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
    /// Before the gate, a skeleton is compared with a track only when its centroid lies within
    /// this (plus the gate's radius) of the track horizontally: a partial skeleton's centroid
    /// (legs only, one arm) can lie this far from the chest of its own track.
    double pre_gate_m = 1.0;
    int confirm_hits = 3;            ///< detections before a track is reported ...
    /// ... or at once when its first skeleton was triangulated from this many views (their
    /// agreement is the evidence repeated detections give); 0: off.
    int confirm_views = 3;
    double timeout_s = 1.0;          ///< a confirmed track unseen this long is removed
    double tentative_timeout_s = 0.3;  ///< likewise for a tentative one
    double default_joint_sigma_m = 0.03;  ///< when a joint comes without a usable covariance
    /// The spread of a skeleton's centroid residual against a track (single-view lifting
    /// errors, a different side of the body seen by each camera): the association's R.
    double association_sigma_m = 0.08;
    /// A skeleton with fewer joints may update a track but not start one (partial views at the
    /// image border or behind furniture made phantom tracks).
    int min_joints_to_start = 8;
    /// Nor may it start one within this horizontal distance of an existing track's centroid: a
    /// camera whose view of a person is blocked by something in front (a table, a chair back)
    /// lifts the person onto the occluder, consistently, beside the true track.
    double new_track_min_distance_m = 0.5;
    /// Two tracks whose joints lie this close (median over shared joints) are one person seen
    /// twice: the younger is merged into the older.
    double merge_distance_m = 0.2;
    /// A joint unmeasured for longer is not reported (its constant-velocity prediction would run
    /// away); it stays in the filter and comes back with the next measurement.
    double joint_report_timeout_s = 0.3;
    /// A confirmed track with fewer current joints is kept but not reported (it coasts).
    int min_reported_joints = 4;
    /// A reported track whose highest current joint is below this height (m above the floor,
    /// world z) is flagged fallen (Track::fallen): a person lying on the floor. A standing
    /// adult's head is at 1.5-1.9 m, a seated one's at 1.1-1.4 m, a kneeling one's near 1 m.
    /// 0 turns the flag off.
    double fallen_height_m = 0.6;
    /// Added (as sigma², isotropic) to every joint's measurement covariance: what the node's
    /// covariance leaves out (the surface-to-joint offset, 2D estimator bias).
    double min_measurement_sigma_m = 0.02;
    /// A joint measurement farther than this (squared Mahalanobis, 3 dof; 16.27 is p = 0.999)
    /// from its filter's prediction is an outlier (a left/right swap, a joint on the
    /// background) and is not applied...
    double joint_gate_chi2 = 16.27;
    /// ... unless this many come in a row: then the filter restarts from the measurement.
    int reinit_after_rejections = 5;
    /// A confirmed track that times out is remembered this long (its id and where it was
    /// last seen, a few bytes each; 0 turns this off) ...
    double reacquire_timeout_s = 10.0;
    /// ... and a new track confirmed within this horizontal distance of where it was lost takes
    /// its id back: a person who steps out of every view (through a door, behind a wall) keeps
    /// the identity when coming back the same way. Without appearance (face re-id) a different
    /// person entering there within the timeout would take it too.
    double reacquire_distance_m = 1.0;
    MotionModelConfig centroid_motion{2.0, 1.0};
    UkfConfig joint_filter{{8.0, 1.0}, 1.0, 2.0, 0.0};  ///< limbs accelerate more than the body
    /// The wrists' and ankles' acceleration variance is joint_filter's times this (hands and
    /// feet accelerate more than the rest of a limb).
    double extremity_accel_scale = 2.0;  // chosen on the simulator (RGB-only), checked on Shelf and RGB-D
    /// Baselines kept beside the UKF, with the very same association and the UKF's joint gate
    /// (a measurement the UKF rejects does not reach them either; for evaluation):
    /// moving averages of the last k measurements of each joint (MAF_k, the seed's baselines),
    /// and the latest measurement of each joint from each camera (the per-frame average of
    /// single-view skeletons). Empty / false: not kept, no cost.
    std::vector<std::size_t> maf_windows;
    bool keep_view_samples = false;
    /// An alpha-beta filter per joint beside the UKF (seed thesis Algorithm 2, the depth-only
    /// skeleton's smoother), fed the same gated measurements; reported by JointOutput::kAlphaBeta.
    bool keep_alpha_beta = false;
    double alpha = 0.5, beta = 0.25 / 1.5;  ///< its gains (steady-state optimal pair for alpha 0.5)
    double alpha_beta_period_s = 1.0 / 30;  ///< one step per period at most, with the mean of the measurements in it
    /// Skeletons that come with the 2D views they were triangulated from (the master's, from
    /// cameras without depth): false, each joint's UKF is updated with the triangulated 3D
    /// joint; true, with each view's pixel through that camera's projection (bearing-only, one
    /// unscented update per view), for the joints the instant triangulated, and for a short
    /// while (bearing_single_view_s) for those only one view sees. Association and track starts
    /// use the triangulated skeleton either way.
    bool bearing_update = true;  // Shelf: average PCP 95.1 -> 95.9, better on both halves (docs/shelf.md)
    double bearing_pixel_sigma_px = 3.0;  ///< a 2D joint of score 1 (grows as 1 / score)
    double bearing_gate_chi2 = 13.82;     ///< per view, on the pixel innovation (2 dof, p = 0.999)
    /// A joint one view sees takes that view's bearing only this long after its last
    /// triangulation (along the ray nothing else holds it); 0: never.
    double bearing_single_view_s = 0.3;
    /// A view whose pixel lies farther than this from the triangulated joint's projection is
    /// not applied (the triangulation's own inlier bound, TriangulationConfig::max_error_px).
    double bearing_max_error_px = 25.0;
};

/// One view behind a triangulated skeleton, for the bearing-only update.
struct BearingView {
    Intrinsics intrinsics;
    Isometry3d T_world_cam = Isometry3d::Identity();
    Skeleton2D skeleton;  ///< pixels in that camera
};

/// Which estimate of the joints Tracks() reports.
enum class JointOutput {
    kUkf,            ///< the unscented Kalman filter of each joint, predicted to the newest stamp
    kMovingAverage,  ///< MAF_k (k must be one of SkeletonTrackerConfig::maf_windows)
    kViewAverage,    ///< mean over cameras of each camera's latest measurement within a window
    kAlphaBeta,      ///< the alpha-beta filter of each joint (keep_alpha_beta), extrapolated to the newest stamp
};

struct TrackOutputOptions {
    JointOutput joints = JointOutput::kUkf;
    std::size_t maf_window = 30;
    double view_window_s = 0.05;  ///< measurements older than this (before the newest stamp) are left out
};

struct SkeletonTrackerStats {
    std::size_t inputs = 0, skeletons = 0;
    std::size_t late_inputs = 0;          ///< older than the newest processed: dropped
    std::size_t empty_skeletons = 0;      ///< no valid joint: ignored
    std::size_t invalid_joints = 0;       ///< NaN or infinite joints: ignored
    std::size_t rejected_joints = 0;      ///< joint measurements outside the joint gate
    std::size_t reinitialized_joints = 0; ///< joint filters restarted after repeated rejections
    std::size_t failed_joint_filters = 0; ///< joint filters whose covariance broke down: restarted
    std::size_t tracks_created = 0, tracks_removed = 0;
    std::size_t tracks_merged = 0;        ///< duplicates removed
    std::size_t not_started = 0;          ///< unmatched skeletons too partial or too close to start a track
    std::size_t tracks_reacquired = 0;    ///< new tracks that took back a lost track's id
    std::size_t bearing_updates = 0;      ///< per-view pixel updates applied (bearing_update)
    std::size_t rejected_bearings = 0;    ///< per-view pixels outside the bearing gate
};

class SkeletonTracker {
public:
    explicit SkeletonTracker(const SkeletonTrackerConfig& config = {});

    /// Processes one camera's skeletons (camera frame; `out.T_world_cam` moves them).
    /// `views`, when given, holds for each of out.skeletons the 2D views it was triangulated
    /// from (used with bearing_update).
    void Process(const NodeOutput& out, const std::vector<std::vector<BearingView>>* views = nullptr);
    /// The confirmed tracks as of the last input, skeletons in the world frame.
    std::vector<Track> Tracks() const { return Tracks(TrackOutputOptions{}); }
    /// The same with another estimate of the joints (baselines). Throws percept::Error for a
    /// MAF window that is not kept.
    std::vector<Track> Tracks(const TrackOutputOptions& options) const;
    /// The newest stamp processed.
    Stamp newest_ns() const { return newest_ns_; }
    const SkeletonTrackerStats& stats() const { return stats_; }
    std::size_t size() const { return tracks_.size(); }
    /// Timed-out tracks still remembered for re-acquisition.
    std::size_t lost_size() const { return lost_.size(); }

private:
    struct ViewSample {
        int camera;
        Stamp t;
        Eigen::Vector3d p;
    };
    struct JointState {
        std::optional<UnscentedKalmanFilter> filter;
        Stamp last_ns = 0;      // the filter's time (it predicts through rejected measurements)
        Stamp measured_ns = 0;  // the last measurement taken: what "fresh" means in reports and merges
        std::vector<MovingAverageFilter> mafs;  // one per config.maf_windows
        std::vector<ViewSample> views;          // latest per camera
        std::optional<AlphaBetaFilter> alpha_beta;
        Stamp alpha_beta_ns = 0;
        Eigen::Vector3d alpha_beta_sum = Eigen::Vector3d::Zero();  // measurements since its last step
        int alpha_beta_n = 0;
        int rejected = 0;                        // consecutive gated-out measurements
    };
    struct TrackState {
        std::int64_t id;
        KalmanFilter centroid;
        std::array<JointState, kNumJoints> joints;
        Stamp first_ns, last_ns, filter_ns;
        int hits = 1;
        bool confirmed = false;
        Eigen::Vector3d last_seen = Eigen::Vector3d::Zero();  ///< centroid after the last update
    };

    void Start(const Skeleton3D& s, const Eigen::Vector3d& centroid, Stamp t, int camera, std::size_t views);
    void UpdateTrack(TrackState& track, const Skeleton3D& s, const Eigen::Vector3d& centroid, Stamp t, int camera,
                     const std::vector<BearingView>* views);
    /// The bearing-only update of one joint from every view that has it; false when no view
    /// has it (or none could be applied), and whether all views were rejected by the gate.
    /// With `triangulated`, views farther than bearing_max_error_px from its projection (those
    /// the triangulation dropped) are skipped.
    bool UpdateFromViews(JointState& js, int joint, const std::vector<BearingView>& views,
                         const std::vector<Isometry3d>& cams_from_world, const Eigen::Vector3d* triangulated,
                         bool& all_rejected);
    void Measure(JointState& js, const Eigen::Vector3d& z, Stamp t, int camera) const;
    Eigen::Vector3d Predicted(const JointState& js, Stamp t) const;  ///< js.filter must be set
    int CameraIndex(const std::string& id);
    /// One input's skeletons in the world frame with their centroids (and views); non-finite
    /// joints dropped, skeletons without a centroid left out (both counted).
    struct WorldSkeletons {
        std::vector<Skeleton3D> skeletons;
        std::vector<Eigen::Vector3d> centroids;
        std::vector<const std::vector<BearingView>*> views;
    };
    WorldSkeletons ToWorld(const NodeOutput& out, const std::vector<std::vector<BearingView>>* views);
    /// The association cost of skeleton i and track k (infinity: never) and the chest each
    /// match would measure, `chests[i * tracks + k]`.
    Eigen::MatrixXd AssociationCosts(const WorldSkeletons& in, Stamp t, std::vector<Eigen::Vector3d>& chests) const;
    /// Removes the tracks unseen for too long (remembering the confirmed ones for
    /// re-acquisition) and forgets lost tracks past reacquire_timeout_s.
    void RemoveTimedOut(Stamp t);
    /// Starts tracks from the unmatched skeletons that have enough joints and no track near.
    void StartUnmatched(const WorldSkeletons& in, const std::vector<bool>& matched, Stamp t, int camera);
    void MergeDuplicates(Stamp t);
    void Confirm(TrackState& track, Stamp t);
    Eigen::Matrix3d JointCovariance(const Joint3D& j) const;
    UkfConfig JointFilterConfig(int joint) const;

    SkeletonTrackerConfig config_;
    struct LostTrack {
        std::int64_t id;
        Eigen::Vector3d position;
        Stamp lost_ns;
    };
    std::vector<TrackState> tracks_;
    std::vector<LostTrack> lost_;  // bounded by reacquire_timeout_s
    std::int64_t next_id_ = 1;
    Stamp newest_ns_ = 0;
    bool any_ = false;
    SkeletonTrackerStats stats_;
    std::map<std::string, int> cameras_;
};

/// The centroid of a skeleton: its chest joint, else the mean of the valid shoulders and hips,
/// else the mean of all valid joints; nullopt without any.
std::optional<Eigen::Vector3d> Centroid(const Skeleton3D& s);

}  // namespace percept::track
