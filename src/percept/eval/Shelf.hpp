#pragma once
/// The Shelf multi-view benchmark (Belagiannis et al., CVPR 2014) in the form the 4D Association
/// code publishes it: per camera and frame, OpenPose BODY_25 joint candidates with the
/// part-affinity score of every candidate pair of every limb, five calibrated RGB cameras, and
/// 3D ground truth for the actors (15 joints). Everything after the CNN runs on it: per-view
/// grouping (the OpenPose decoder's assembly stage), the master's cross-view association,
/// triangulation and the skeleton tracker. Scored by PCP per actor, as the literature does.
///
/// Formats: see docs/results-shelf.md and the data's own description; a malformed file is a
/// percept::Error naming the file, the frame and what was expected.
#include "percept/core/Camera.hpp"
#include "percept/core/Skeleton.hpp"
#include "percept/eval/Metrics.hpp"
#include "percept/pipeline/Master.hpp"
#include "percept/pipeline/PipelineConfig.hpp"
#include "percept/pose/OpenPose.hpp"

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace percept::eval {

/// The 15 joints of the Shelf ground truth, in its order.
constexpr int kShelfJoints = 15;
/// One ground-truth person of one frame (world frame, metres).
struct ShelfPerson {
    int id = -1;  ///< 0, 1, 2: actors 1, 2, 3 (scored); others are not scored
    std::array<Eigen::Vector3d, kShelfJoints> joints{};
    std::array<bool, kShelfJoints> valid{};
};

struct ShelfData {
    NetworkInfo network;  ///< the RGB-only cameras "0".."4" with their calibration
    /// detections[frame][camera]: BODY_25 candidates in image pixels, limb scores in
    /// Body25Layout() limb order.
    std::vector<std::vector<pose::PartCandidates>> detections;
    std::vector<std::vector<ShelfPerson>> truth;  ///< truth[frame]
};

/// Reads calibration.json, detection/<camera>.txt and gt.txt from `dir`. Throws percept::Error.
ShelfData LoadShelf(const std::filesystem::path& dir);

/// How the truth's two head joints (12 bottom, 13 top) are derived from a percept skeleton. Both
/// start from the chest c (mid-shoulders) and the midpoint e of the ears (of the eyes when an ear
/// is missing), with bottom = c + 0.5 (e − c).
enum class ShelfHeadRule {
    /// top = e + 0.5 (e − c): the rule of the naive baseline described with the data (with the
    /// shoulders' midpoint for OpenPose's neck); not tuned on Shelf. percept's default.
    kEars,
    /// top = bottom + 0.125 f + 0.145 z, with z the world's up and f the unit facing direction
    /// (c − pelvis) × (right shoulder − left shoulder): the rule of 4D Association's own Shelf
    /// evaluation (zhangyux15/4d_association, evaluate_shelf/main.cpp, MappingToShelf), whose
    /// published numbers were scored with it. Its constants are theirs, not percept's.
    kFourDAssociation,
};

/// The Shelf ground truth's 15 joints estimated from a percept skeleton (COCO-17 + chest), and
/// which of them it has. Head by `rule`; the pelvis is the midpoint of the hips.
std::array<std::optional<Eigen::Vector3d>, kShelfJoints> ShelfJointsFromSkeleton(
    const Skeleton3D& s, ShelfHeadRule rule = ShelfHeadRule::kEars);

/// The ten PCP limbs: (joint a, joint b) of the Shelf ground truth, and their names.
struct ShelfLimb {
    int a, b;
    const char* name;
};
const std::array<ShelfLimb, 10>& ShelfLimbs();

struct ShelfConfig {
    pipeline::PipelineConfig pipeline;  ///< the master's settings (tracker, triangulation)
    pose::OpenPoseConfig grouping;      ///< the per-view grouping's thresholds
    double rate_hz = 25.0;              ///< frame stamps are index / rate_hz
    std::size_t first_frame = 0;
    std::size_t frame_count = 0;        ///< 0: to the end
    /// The estimate scored: the skeleton tracker's tracks ("tracks"), or each frame's
    /// triangulated skeletons before tracking ("triangulated").
    std::string scored = "tracks";
    /// Called after each frame is scored with the frame index, the estimates scored and their
    /// ids (for dumping them; `percept eval shelf --estimates`).
    std::function<void(std::size_t, const std::vector<Skeleton3D>&, const std::vector<std::int64_t>&)> on_frame;
};

/// Correct and scored limbs per actor.
struct ShelfPcpTally {
    std::array<std::size_t, 3> total{}, correct{};
    double Pcp(int actor) const {
        return total[actor] ? 100.0 * double(correct[actor]) / double(total[actor]) : 0.0;
    }
    /// The mean over the actors that appear in the frames scored.
    double Average() const {
        double sum = 0;
        int n = 0;
        for (int a = 0; a < 3; ++a)
            if (total[a]) sum += Pcp(a), ++n;
        return n ? sum / n : 0.0;
    }
};

struct ShelfResult {
    std::size_t frames = 0;
    /// The same estimates scored as 4D Association's evaluation code scores them: the head by
    /// ShelfHeadRule::kFourDAssociation, actors matched one-to-one to estimates (Hungarian on
    /// the mean joint distance), an actor left without an estimate not counted. The
    /// like-for-like comparison with their published numbers; percept's own protocol (`pcp`)
    /// is the stricter one.
    ShelfPcpTally four_d_protocol;
    ShelfPcpTally pcp;  ///< percept's protocol: every actor-frame counts, a miss scores 0
    std::array<std::array<std::size_t, 10>, 3> limb_correct_by_type{};  ///< [actor][limb]
    std::array<std::array<std::size_t, 10>, 3> limb_total_by_type{};
    std::array<std::size_t, 3> person_frames{}, person_missed{};  ///< actor present / no estimate matched
    RunningStat mpjpe_m;  ///< over the joints of matched actors
    std::array<RunningStat, kShelfJoints> joint_error_m;
    ClearMot mot;         ///< the actors, pelvis within 0.5 m
    std::size_t estimates = 0, truth_people = 0;  ///< people estimated / in the truth, over all frames
    double seconds_grouping = 0, seconds_master = 0;  ///< CPU time after the CNN, one thread
    pipeline::MasterStats master;
    track::SkeletonTrackerStats tracker;
    double Pcp(int actor) const { return pcp.Pcp(actor); }
    double PcpAverage() const { return pcp.Average(); }
    double FramesPerSecond() const {
        const double s = seconds_grouping + seconds_master;
        return s > 0 ? double(frames) / s : 0.0;
    }
};

/// Runs the frames through per-view grouping and one Master (deterministic, one thread) and
/// scores each frame after all its views are in. A ground-truth actor is matched, per frame, to
/// the estimated person with the smallest mean distance over the joints both have (within 0.5 m
/// at the pelvis-free mean); an actor with no estimate scores 0 for every limb.
ShelfResult RunShelf(const ShelfData& data, const ShelfConfig& config,
                     const std::function<void(const std::string&)>& progress = {});

/// How the real detector behaves on Shelf, per view, against the ground truth projected into
/// each camera: the errors an oracle must reproduce. Measured on the 12 body joints the
/// truth has (shoulders to ankles); a person's size is the height of the box of those 12
/// projected joints. An actor is matched, per view, to the 2D skeleton with the smallest
/// mean relative error over the joints both have (at most 0.15 of the size); a joint error
/// over 0.1 of the size is "gross" (a limb on the wrong person, the background).
struct DetectorBehaviour {
    std::size_t actor_views = 0;        ///< actor x view instants with >= 8 of the 12 joints inside the image
    std::size_t actor_views_missed = 0; ///< ... with no skeleton matched
    std::size_t whole_swaps = 0;        ///< matched skeletons fitting better with left and right exchanged
    std::size_t skeletons = 0;          ///< 2D skeletons grouped per view
    std::size_t unmatched_skeletons = 0;  ///< near no actor (the fourth person is not in the truth)
    std::array<std::size_t, 12> joints{}, missed{}, gross{};  ///< per body joint of matched skeletons
    std::array<double, 12> sigma_rel{};  ///< RMS per axis of the non-gross errors / size
    std::array<RunningStat, 12> error_rel;  ///< |error| / size of the non-gross ones
    RunningStat gross_rel;                  ///< |error| / size of the gross ones
    RunningStat size_px;
    double frames_processed = 0;
};
/// Body joint k (0..11) of the measurement: COCO-17 index.
int DetectorBehaviourJoint(int k);
DetectorBehaviour MeasureShelfDetector(const ShelfData& data, const pose::OpenPoseConfig& grouping = {});
/// The behaviour as a Markdown section and as the `oracle:` keys of a pipeline YAML file.
std::string DetectorBehaviourMarkdown(const DetectorBehaviour& b);
std::string DetectorBehaviourOracleYaml(const DetectorBehaviour& b);

/// The Markdown report: PCP per actor and limb beside the published results, MPJPE, MOT, speed.
std::string ShelfMarkdownReport(const ShelfResult& r, const ShelfConfig& config);

}  // namespace percept::eval
