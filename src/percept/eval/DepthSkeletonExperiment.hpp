#pragma once
/// The depth-only skeleton against simulator ground truth (seed thesis Sec. 3.5, Table 3.1):
/// ε of Eq. 3.11 (the mean over frames of the mean joint error) for the rows of the seed's table,
/// per person, per joint and with 1, 2 and 4 cameras.
///
/// Rows: (a) the forest on a camera's whole depth image, joints from the person's window (no
/// people detection); (b) one camera's depth image with everything but the detected person at the
/// far value; (c) (b) through the alpha-beta filter (Algorithm 2); (d) the per-joint average of
/// the single-view skeletons of all cameras; (e) the multi-view skeleton at the depth level
/// (fusion, frontal view, virtual image); (f) the RGB pipeline's reference on the same frames: the
/// 2D oracle (true joints with noise) lifted with the median depth, averaged over the cameras.
///
/// Every camera is rendered at the same true instant (the seed's Kinects were not synchronized
/// either, but the skeleton is per instant here). People are found by percept's people detector
/// (depth only, no classifier, calibrated floor) and matched to the truth by their centroid.

#include "percept/core/JointModel.hpp"
#include "percept/fusion/DepthSkeleton.hpp"

#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace percept::eval {

/// The joints ε is computed over: nose, shoulders, elbows, wrists, hips, knees, ankles.
const std::vector<Joint>& DepthSkeletonJoints();

struct DepthSkeletonEvalConfig {
    std::filesystem::path scenario;
    double duration_s = 0;  ///< 0: the scenario's own
    double step_s = 0.5;    ///< one instant every this many seconds
    int cameras = 0;        ///< use the first n cameras (0: all)
    fusion::DepthSkeletonConfig skeleton;
    /// Alpha-beta filter (Algorithm 2): body joints and the faster hands.
    double alpha = 0.5, beta = 0.25 / 1.5, hand_alpha = 0.8, hand_beta = 0.64 / 1.2;
    double match_m = 0.5;   ///< a detection farther from every true person is unmatched
    bool rows_single = true, row_whole = true, row_oracle = true;
    /// A calibration error: each camera's pose as the skeleton sees it is off by this much (a
    /// fixed random direction per camera), the detection keeps the true floor.
    double calibration_error_m = 0, calibration_error_deg = 0;
    /// Also row (e0): (e) without ICP.
    bool compare_icp = false;
};

struct RowScore {
    std::string key, name;
    double eps_mm = 0;                        ///< Eq. 3.11
    std::map<std::int64_t, double> per_person_mm;
    std::array<double, kNumJoints> per_joint_mm{};  ///< NaN where never estimated
    std::array<std::size_t, kNumJoints> per_joint_n{};
    std::size_t frames = 0;                   ///< person-frames with a skeleton
    std::size_t expected = 0;                 ///< person-frames it was asked for
    double coverage = 0;                      ///< joints estimated / joints asked for
};

struct DepthSkeletonEvalResult {
    std::string scenario;
    int cameras = 0;
    std::size_t instants = 0, truth_person_frames = 0, detected_person_frames = 0;
    std::vector<RowScore> rows;
    /// Facing (front/back) decided right, by cue, on the fused path.
    std::map<std::string, std::pair<std::size_t, std::size_t>> facing;  ///< cue -> (right, total)
    std::map<std::string, std::size_t> statuses;  ///< fused path: status -> count
    std::size_t icp_accepted = 0, icp_refused = 0, flipped_single = 0;
    std::size_t facing_refined = 0;  ///< fused frames labelled again at their own joints' facing
    std::map<std::string, std::size_t> icp_statuses;  ///< every ICP run: status -> count
    double fused_ms_mean = 0, fused_ms_p95 = 0;  ///< EstimateFused per person, one core
    const RowScore* Row(const std::string& key) const;
};

DepthSkeletonEvalResult RunDepthSkeletonEval(const DepthSkeletonEvalConfig& config,
                                             std::shared_ptr<const fusion::BodyPartForest> forest,
                                             const std::function<void(const std::string&)>& log = {});

/// The report: one table per result, the seed's Table 3.1 beside it.
std::string DepthSkeletonMarkdown(const std::vector<DepthSkeletonEvalResult>& results, const std::string& command);

}  // namespace percept::eval
