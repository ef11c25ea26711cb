#pragma once
/// Accuracy of tracked 3D poses against ground truth:
///  - 3D MPJPE per joint (mean ± std of |P_track − P_truth|, metres);
///  - the reprojection error per joint on a reference camera (seed thesis Table 4.1:
///    e = |p* − K·T_cam_world·P|, pixels, p* the true 2D joint);
///  - CLEAR MOT (Bernardin & Stiefelhagen 2008): MOTA, MOTP, ID switches, misses, false
///    positives, with a distance threshold on the chest.

#include "percept/core/Camera.hpp"
#include "percept/core/GroundTruth.hpp"
#include "percept/core/Track.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace percept::eval {

/// Binary classification counts and the scores of the seed thesis (Eqs. 6.3-6.6).
struct BinaryCounts {
    std::size_t tp = 0, fp = 0, tn = 0, fn = 0;
    void Add(bool predicted, bool actual) {
        if (predicted) (actual ? tp : fp)++;
        else (actual ? fn : tn)++;
    }
    std::size_t Total() const { return tp + fp + tn + fn; }
    BinaryCounts& operator+=(const BinaryCounts& o) {
        tp += o.tp, fp += o.fp, tn += o.tn, fn += o.fn;
        return *this;
    }
    double Accuracy() const { return Total() ? double(tp + tn) / double(Total()) : 0.0; }
    double Precision() const { return tp + fp ? double(tp) / double(tp + fp) : 0.0; }
    double Recall() const { return tp + fn ? double(tp) / double(tp + fn) : 0.0; }
    /// F-beta; beta = 0.5 weighs precision more (Eq. 6.6).
    double F(double beta = 0.5) const {
        const double p = Precision(), r = Recall(), b2 = beta * beta;
        return p + r > 0 ? (1 + b2) * p * r / (b2 * p + r) : 0.0;
    }
};

/// Mean and standard deviation by Welford's method.
struct RunningStat {
    std::size_t n = 0;
    double mean = 0, m2 = 0;
    void Add(double x) {
        ++n;
        const double d = x - mean;
        mean += d / static_cast<double>(n);
        m2 += d * (x - mean);
    }
    double Std() const { return n > 1 ? std::sqrt(m2 / static_cast<double>(n - 1)) : 0.0; }
    /// Adds another stat's samples (Chan et al.'s pairwise combination).
    void Merge(const RunningStat& o) {
        if (o.n == 0) return;
        const double na = static_cast<double>(n), nb = static_cast<double>(o.n), d = o.mean - mean;
        mean += d * nb / (na + nb);
        m2 += o.m2 + d * d * na * nb / (na + nb);
        n += o.n;
    }
};

struct JointErrors {
    std::array<RunningStat, kNumJoints> joint;  ///< per joint (COCO-17 + chest)
    RunningStat all;                            ///< over every joint
    void Add(int j, double e) {
        joint[static_cast<std::size_t>(j)].Add(e);
        all.Add(e);
    }
};

struct EvalConfig {
    double match_threshold_m = 0.5;  ///< a track and a person are the same when their chests are closer
    /// An ID switch after the person was unmatched this long (left the room, hidden) is also
    /// counted apart: without re-identification a tracker cannot keep that identity.
    double reentry_gap_s = 1.5;
    int min_visible_joints = 4;      ///< a person counts (for MOT) when a camera sees this many joints
};

struct ClearMot {
    std::size_t frames = 0, ground_truth = 0, matches = 0, misses = 0, false_positives = 0, id_switches = 0;
    std::size_t id_switches_after_absence = 0;  ///< of id_switches: the person was unmatched > reentry_gap_s
    double distance_sum = 0;
    double Mota() const {
        return ground_truth ? 1.0 - double(misses + false_positives + id_switches) / double(ground_truth) : 0.0;
    }
    double MotpM() const { return matches ? distance_sum / double(matches) : 0.0; }
};

/// One evaluation instant's truth: the people, which of them the cameras see, and the
/// reference camera's view of them.
struct TruthInstant {
    const GroundTruthFrame* world = nullptr;
    std::set<std::int64_t> visible;        ///< people ids some camera sees (the rest: don't care)
    const CameraTruthFrame* reference = nullptr;  ///< 2D truth on the reference camera (may be null)
    const CameraInfo* reference_camera = nullptr;
    Isometry3d T_world_reference = Isometry3d::Identity();
};

/// CLEAR MOT bookkeeping over a run: at each instant, last instant's correspondences still
/// within the threshold are kept, the rest assigned by the Hungarian algorithm on distance;
/// people marked "don't care" (no camera sees them) are neither misses nor, when a track is on
/// them, false positives.
class MotAccumulator {
public:
    explicit MotAccumulator(EvalConfig config = {}) : config_(config) {}
    /// `dist(i, k)`: distance between person i and track k (infinity: never the same). Returns,
    /// per person, the index of the track matched to them (-1: none, or a don't-care person).
    std::vector<int> Add(Stamp stamp_ns, const std::vector<std::int64_t>& person_ids, const std::vector<bool>& care,
                         const std::vector<std::int64_t>& track_ids,
                         const std::function<double(std::size_t, std::size_t)>& dist);
    const ClearMot& mot() const { return mot_; }

private:
    EvalConfig config_;
    ClearMot mot_;
    std::map<std::int64_t, std::int64_t> last_track_of_;  // person id -> track id last matched
    std::map<std::int64_t, Stamp> last_match_ns_;         // person id -> when
};

class PoseEvaluator {
public:
    explicit PoseEvaluator(EvalConfig config = {}) : mot_(config) {}

    /// Scores the tracks at one instant (skeletons in the world frame).
    void Add(const std::vector<Track>& tracks, const TruthInstant& truth);

    const JointErrors& mpjpe_m() const { return mpjpe_; }
    const JointErrors& reprojection_px() const { return reprojection_; }
    const ClearMot& mot() const { return mot_.mot(); }

private:
    JointErrors mpjpe_, reprojection_;
    MotAccumulator mot_;
};

/// The people a camera's truth frame shows with at least `min_joints` visible joints.
std::set<std::int64_t> VisiblePeople(const CameraTruthFrame& truth, int min_joints);

/// What the cameras saw, kept as their frames are loaded (from any thread), to score the
/// master's output at each reference-camera frame later: per camera the people it saw by
/// stamp, and the reference camera's 2D truth (label images left out). Thread-safe.
class TruthLog {
public:
    /// `keep_s` > 0: entries older than this before the newest are forgotten (long runs).
    TruthLog(std::string reference_camera, int min_visible_joints, double keep_s = 0);

    void Add(const std::string& camera_id, const CameraTruthFrame& truth);

    struct Entry {
        CameraTruthFrame reference;        ///< the reference camera's truth at that frame
        std::set<std::int64_t> visible;    ///< seen by the cameras asked for, at or before the stamp
    };
    /// The truth of reference frame `index` (stamp `stamp_ns`), with the people visible to
    /// `cameras` (null: every camera); nullopt when that frame has no truth.
    std::optional<Entry> Find(std::int64_t index, Stamp stamp_ns, const std::set<std::string>* cameras) const;
    const std::string& reference_camera() const { return reference_; }

private:
    std::string reference_;
    int min_visible_joints_;
    Stamp keep_ns_;
    mutable std::mutex mutex_;
    std::map<std::string, std::deque<std::pair<Stamp, std::set<std::int64_t>>>> visible_;
    std::map<std::int64_t, CameraTruthFrame> reference_frames_;
};

/// The world truth at a true time (the simulator's, a recording's ground truth); nullopt where
/// there is none.
using WorldTruthAt = std::function<std::optional<GroundTruthFrame>(Stamp true_ns)>;

/// What a reference-camera output is scored against: its truth-log entry and the world truth at
/// that frame's true time.
struct ReferenceTruth {
    TruthLog::Entry entry;
    GroundTruthFrame world;
    /// The instant for PoseEvaluator::Add; valid while this object lives.
    TruthInstant Instant(const CameraInfo* reference_camera, const Isometry3d& T_world_reference) const;
};
/// The truth of a node output of the log's reference camera, with the people visible to
/// `cameras` (null: all); nullopt for another camera's output or a frame without truth.
std::optional<ReferenceTruth> TruthForOutput(const TruthLog& log, const NodeOutput& out, const WorldTruthAt& world,
                                             const std::set<std::string>* cameras = nullptr);

}  // namespace percept::eval
