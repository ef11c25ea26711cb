#pragma once
/// Training of the fallen-person detector (`percept fall train`): classifier 1 on labelled patches,
/// classifier 2 on the clusters classifier 1 makes
/// on the same frames, the random forest of baseline B on Euclidean clusters (seed thesis
/// Sec. 6.3). Scores: eval/FallExperiment.hpp.
#include "percept/train/FallData.hpp"

#include <filesystem>
#include <memory>

namespace percept::train {

struct FallModels {
    std::shared_ptr<fall::FallModel> patch, cluster, baseline;
};

struct FallTrainingConfig {
    fall::SvmParams patch_svm{};  ///< C = 62.5, gamma = 0.51 without grid search
    fall::SvmParams cluster_svm{.c = 312.5, .gamma = 2.25e-3};
    fall::ForestParams forest{};
    /// Classifier 1 trains on a random subset (the grid search trains 300 SVMs): at most
    /// max_positive_patches positives and negatives_per_positive times as many negatives.
    /// Frames hold ~9 negative patches per positive; a balanced subset made a classifier that
    /// called too many furniture patches persons in the cluttered rooms.
    std::size_t max_positive_patches = 2000;
    double negatives_per_positive = 2.0;
    /// The detector whose clusters classifier 2 learns (its clustering settings matter).
    fall::FallDetectorConfig detector{};
    double match_m = 1.0;  ///< a cluster within this of a lying person is a person (Sec. 6.3)
    /// Classifier 2 also learns every training lying person stood up (StandUp, both ends down)
    /// as not fallen: the clusters it sees of people standing are otherwise only the simulator's
    /// few standing people's legs.
    bool standing_negatives = true;
    fall::BaselineConfig baseline{};
    std::uint32_t seed = 1;
};

struct FallTrainingStats {
    std::size_t frames = 0, patches_pos = 0, patches_neg = 0, clusters_pos = 0, clusters_neg = 0;
    std::size_t baseline_pos = 0, baseline_neg = 0;
    std::size_t clusters_standing = 0;  ///< of clusters_neg: from lying people stood up
};

/// A lying body stood up: its points rotated about one end of their floor-aligned box's long
/// axis (`other_end`: the other end down) so that axis is vertical, then cut to the detector's
/// band above the floor (0.03 m < z <= roi_height_m). What the detector sees of the same body
/// standing.
std::vector<Eigen::Vector3f> StandUp(std::span<const Eigen::Vector3f> body, bool other_end, double roi_height_m = 0.7);

/// The points (indices into r.points) of a candidate's patches.
std::vector<std::size_t> CandidatePoints(const fall::FallResult& r, const fall::FallCandidate& c);

/// Throws percept::Error when a class has no samples.
FallModels TrainFallModels(const std::vector<FallFrame>& frames, const FallTrainingConfig& config,
                           FallTrainingStats* stats = nullptr,
                           const std::function<void(const std::string&)>& progress = {});

}  // namespace percept::train
