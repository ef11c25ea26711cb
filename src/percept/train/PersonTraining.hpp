#pragma once
/// Training of percept's person classifier (`percept train person-classifier`): simulated
/// scenarios are rendered at a fixed step, the people detector (without a classifier) proposes
/// its candidate clusters, and each candidate is labelled by the ground truth (a person seen by
/// that camera within match_m of the candidate: positive; nobody near: negative); random
/// windows away from every person add background negatives. A linear SVM is trained on the
/// HOG vectors of one image kind (color or IR) and checked on a held-out part of the samples.
#include "percept/detect/ClassifierImage.hpp"
#include "percept/detect/PeopleDetector.hpp"
#include "percept/core/Image.hpp"
#include "percept/core/Skeleton.hpp"
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace percept::train {

struct PersonTrainingConfig {
    std::vector<std::filesystem::path> scenarios;
    detect::ImageKind image = detect::ImageKind::kColor;  ///< which cameras' images to learn from
    double duration_s = 0;       ///< per scenario; 0: the scenario's own
    double step_s = 0.5;         ///< one frame per camera every step_s
    /// Added to each scenario's seed, so that training never sees the evaluation's people.
    std::uint64_t seed_offset = 1000;
    double match_m = 0.35;       ///< candidate-to-person distance for a positive
    double ambiguous_m = 0.8;    ///< candidates between match_m and this of a person are skipped
    int random_negatives_per_frame = 2;
    /// Real photos, image folders or videos of people (photos: an image file or a folder of them):
    /// the whole standing people that
    /// `real_pose` (a 2D pose estimator; MoveNet in `percept train`) finds in them are
    /// positives, boxed by detect::StandingBoxFromPose, and mirrored left-right (auto-labelled:
    /// only poses scoring at least real_positive_min_score, whose box lies inside the image and
    /// overlaps no other person's by more than 0.3 IoU). Without real positives a classifier
    /// trained on renders and real negatives learns render against photograph.
    std::vector<std::filesystem::path> real_positives;
    std::function<std::vector<Skeleton2D>(const ColorImage&)> real_pose;
    int real_positive_frame_step = 10;      ///< every n-th frame of a video (every image of a folder)
    float real_positive_min_score = 0.3f;   ///< the pose's score
    double real_positive_min_height_px = 80;
    bool mirror_real_positives = true;
    /// Each training real positive counts this many times (the rendered ones outnumber them).
    int real_positive_copies = 1;
    /// Real samples held out of training (every 5th block of 50 video frames, every 5th image
    /// of a folder and of the negatives) measure the classifier on real pixels; with this on,
    /// the bias moves so that 0 is their equal-error score. Off by default: held-out frames of
    /// the same video are the same scene and people (vtest.avi's give ROC AUC 1.0), and the
    /// threshold they give does not carry over to other photos (docs/detect.md).
    bool calibrate_on_real = false;
    /// Real images known to hold nobody (photos of rooms, streets, objects, paintings): their
    /// sliding person boxes are negatives, so that the classifier does not learn renders only
    /// (trained on renders alone it accepted a third of real background windows and posters).
    std::vector<std::filesystem::path> real_negatives;
    std::vector<double> real_negative_heights = {0.25, 0.4, 0.6, 0.8};  ///< box heights / image height
    std::size_t real_negatives_per_image = 150;  ///< evenly subsampled boxes of each image
    /// Hard-negative mining (Dalal & Triggs 2005) on the real negatives: after a first training,
    /// every sliding box of them scoring above this is added and the SVM trained again.
    /// Infinity: no mining.
    double hard_negative_score = -0.5;
    std::size_t hard_negatives_per_image = 300;
    double c = 0.01;             ///< SVM C
    double holdout_fraction = 0.2;  ///< samples kept out of training to measure accuracy
    detect::PeopleDetectorConfig detector;
};

struct PersonTrainingResult {
    std::shared_ptr<detect::HogSvmClassifier> classifier;
    std::size_t positives = 0, negatives = 0, frames = 0;
    std::size_t real_negatives = 0, hard_negatives = 0;  ///< of negatives: from the real images, mined
    std::size_t real_positives = 0;                     ///< of positives: from real images (mirrors included)
    std::size_t real_positive_frames = 0;               ///< real frames the pose estimator ran on
    std::size_t real_holdout_positives = 0, real_holdout_negatives = 0;
    double real_holdout_auc = 0, real_equal_error_rate = 0;  ///< on the held-out real samples
    float bias_shift = 0;  ///< added to the bias by calibrate_on_real
    // held-out samples
    std::size_t test_tp = 0, test_fp = 0, test_tn = 0, test_fn = 0;
    double TestAccuracy() const {
        const double n = double(test_tp + test_fp + test_tn + test_fn);
        return n > 0 ? double(test_tp + test_tn) / n : 0;
    }
    double TestRecall() const { return test_tp + test_fn ? double(test_tp) / double(test_tp + test_fn) : 0; }
    double TestPrecision() const { return test_tp + test_fp ? double(test_tp) / double(test_tp + test_fp) : 0; }
};

/// The score t (accept scores >= t) at which the positives' miss rate and the negatives' false
/// acceptance rate are closest (the equal error rate), and that rate. Among equally good
/// thresholds the lowest is taken, moved halfway down to the next lower score: with the two
/// sets apart, halfway between the strongest negative and the weakest positive. Throws
/// percept::Error when either set is empty.
std::pair<float, double> EqualErrorThreshold(std::vector<float> positives, std::vector<float> negatives);

/// Throws percept::Error for an unreadable scenario or when no samples of one class were found.
PersonTrainingResult TrainPersonClassifier(const PersonTrainingConfig& config,
                                           const std::function<void(const std::string&)>& progress = {});

}  // namespace percept::train
