#pragma once
/// Training of percept's person classifier (`percept train person-classifier`): simulated
/// scenarios are rendered at a fixed step, the people detector (without a classifier) proposes
/// its candidate clusters, and each candidate is labelled by the ground truth (a person seen by
/// that camera within match_m of the candidate: positive; nobody near: negative); random
/// windows away from every person add background negatives. A linear SVM is trained on the
/// HOG vectors of one image kind (color or IR) and checked on a held-out part of the samples.
#include "percept/detect/ClassifierImage.hpp"
#include "percept/detect/PeopleDetector.hpp"
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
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
    // held-out samples
    std::size_t test_tp = 0, test_fp = 0, test_tn = 0, test_fn = 0;
    double TestAccuracy() const {
        const double n = double(test_tp + test_fp + test_tn + test_fn);
        return n > 0 ? double(test_tp + test_tn) / n : 0;
    }
    double TestRecall() const { return test_tp + test_fn ? double(test_tp) / double(test_tp + test_fn) : 0; }
    double TestPrecision() const { return test_tp + test_fp ? double(test_tp) / double(test_tp + test_fp) : 0; }
};

/// Throws percept::Error for an unreadable scenario or when no samples of one class were found.
PersonTrainingResult TrainPersonClassifier(const PersonTrainingConfig& config,
                                           const std::function<void(const std::string&)>& progress = {});

}  // namespace percept::train
