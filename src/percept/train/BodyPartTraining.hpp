#pragma once
/// Training data and training of the depth-only skeleton's body-part forest (seed thesis
/// Sec. 3.4.2; Shotton et al. 2011 trained on synthetic depth the same way): simulated people
/// in varied shapes, poses and views, rendered with depth-sensor noise and the 23 part labels,
/// seen as the forest sees them in use: (1) one camera's depth image with everything but the
/// person at the far value, and (2) the fused points of all cameras turned to the frontal view
/// and rendered into the virtual depth image, with jitter of the facing, distance and height.
/// Each image is also mirrored (left and right parts swapped).

#include "percept/core/GroundTruth.hpp"
#include "percept/fusion/BodyPartForest.hpp"
#include "percept/fusion/BodyParts.hpp"
#include "percept/fusion/DepthSkeleton.hpp"
#include "percept/fusion/FrontalView.hpp"
#include "percept/sim/Simulator.hpp"

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace percept::train {

/// Every camera of `sim` rendered at true time t (frame number round(t · rate)).
std::vector<sim::SimFrame> RenderInstant(const sim::Simulator& sim, double t_s);

/// One person as one camera sees them, from the simulator's person mask.
struct LabelledView {
    std::size_t camera = 0;
    std::int64_t person_id = -1;
    fusion::PersonView view;           ///< the person's points (camera frame)
    std::vector<std::uint8_t> parts;   ///< each point's true part label
    std::array<int, 4> box{0, 0, -1, -1};  ///< x0, y0, x1, y1 of the person's pixels
};
/// The people of `frames` (one per camera of `sim`) with at least min_pixels depth pixels each.
std::vector<LabelledView> TruthViews(const sim::Simulator& sim, const std::vector<sim::SimFrame>& frames, int min_pixels);

/// The direction (world x, y) a true skeleton faces: from the right hip to the left hip,
/// turned by −90° about z (and the shoulders when the hips are missing).
Eigen::Vector2d TruthFacing(const Skeleton3D& skeleton);

struct BodyPartDataConfig {
    std::vector<std::filesystem::path> scenarios;
    std::uint64_t seed_offset = 3000;  ///< added to each scenario's seed: other people than in the evaluation
    double duration_s = 0;             ///< per scenario (0: the scenario's own)
    double step_s = 1.0;               ///< one instant every this many seconds
    int min_pixels = 500;              ///< a person's pixels in a camera to be used
    bool single_view = true, frontal = true, mirror = true;
    fusion::VirtualViewConfig view;
    double yaw_jitter_deg = 12, distance_jitter_m = 0.6, height_jitter_m = 0.15;
    /// Every n-th instant goes to the held-out set instead (0: none).
    int holdout_every = 5;
};

struct BodyPartData {
    std::vector<fusion::DepthCrop> train, holdout;
    std::size_t instants = 0;
    /// The joint offsets (JointEstimatorConfig::offsets) measured on the training images: the
    /// mean of truth − estimate from the true labels, along the horizontal viewing ray and up.
    fusion::BodyPartForest::JointOffsets offsets{};
    std::array<std::size_t, kNumJoints> offset_samples{};
};

BodyPartData MakeBodyPartData(const BodyPartDataConfig& config, const std::function<void(const std::string&)>& log = {});

/// Per-pixel scores of a forest on labelled images.
struct PartScores {
    std::array<std::array<std::uint64_t, fusion::kNumLabels>, fusion::kNumLabels> confusion{};  ///< [truth][predicted]
    std::uint64_t pixels = 0, correct = 0;
    double Accuracy() const { return pixels ? double(correct) / double(pixels) : 0.0; }
    /// Recall of one part (correct / its pixels); NaN without pixels.
    double PartAccuracy(int label) const;
    /// Mean of the per-part accuracies (parts with pixels).
    double MeanPartAccuracy() const;
};
PartScores ScoreForest(const fusion::BodyPartForest& forest, std::span<const fusion::DepthCrop> images, int stride = 1);

/// The confusion matrix as a picture (rows truth, columns predicted, row-normalized).
void WriteConfusionImage(const PartScores& scores, const std::filesystem::path& png);

}  // namespace percept::train
