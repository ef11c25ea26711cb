#pragma once
/// The person classifier on real photos: windows of annotated people (positives) against
/// windows of real scenes without people (negatives), scored by each classifier at its own
/// operating threshold (`percept eval person-classifier`). The people detector's classifier
/// sees windows with PCL's geometry (detect/PersonClassifier.hpp); here a window is placed from
/// the person's annotated box, so the test is of the classifier alone, on real pixels.

#include "percept/detect/PersonClassifier.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace percept::eval {

/// Which annotated people are whole, upright and large enough to be positives.
struct PersonWindowSelection {
    double min_height_px = 80;   ///< the annotation's box
    double min_aspect = 1.6;     ///< box height / width: standing or walking, not sitting or cropped
    /// Negative windows: a person-shaped box (width = aspect_of_negatives x height) of these
    /// heights (fractions of the image height), on a grid of half a box width and a quarter
    /// of its height, kept when it overlaps no annotated person's box by more than
    /// max_negative_iou and its centre lies in none.
    std::vector<double> negative_heights = {0.4, 0.6, 0.8};
    double aspect_of_negatives = 0.4;
    double max_negative_iou = 0.1;
    std::size_t max_negatives_per_image = 60;  ///< evenly subsampled beyond this
};

/// One window: where it is and what it shows.
struct LabelledWindow {
    std::filesystem::path image;
    std::string source;   ///< "people" (annotated), "desk" (a scene without people), "background" (photo parts without annotated people)
    Eigen::Vector4d box;  ///< x, y, width, height (pixels)
    bool person = false;
};

/// Positives from every COCO-style annotation file under `pose2d_data` (sets as in
/// `eval pose2d`); negatives from the background of those photos and from the images in
/// `people_free` (real scenes known to hold nobody). Throws percept::Error for an unreadable
/// annotation file.
std::vector<LabelledWindow> RealPersonWindows(const std::filesystem::path& pose2d_data,
                                              const std::vector<std::filesystem::path>& people_free,
                                              const PersonWindowSelection& selection = {});

struct NamedClassifier {
    std::string name;
    std::shared_ptr<const detect::PersonClassifier> classifier;
    float threshold = 0;  ///< a window is a person when its score is at least this
};

struct ClassifierWindowScores {
    std::string name, describe;
    float threshold = 0;
    std::vector<float> people, desk, background;  ///< the scores, by window source
    /// The share of `scores` at or above the threshold.
    double Accepted(const std::vector<float>& scores) const;
    /// Area under the ROC curve of people against every negative (ties count half).
    double Auc() const;
};

struct PersonWindowReport {
    std::size_t images = 0;
    std::vector<LabelledWindow> windows;
    std::vector<ClassifierWindowScores> classifiers;
};

/// Scores every window with every classifier (images read once). Throws percept::Error for an
/// unreadable image.
PersonWindowReport ScorePersonWindows(const std::vector<LabelledWindow>& windows,
                                      const std::vector<NamedClassifier>& classifiers);

std::string PersonWindowMarkdown(const PersonWindowReport& report);

}  // namespace percept::eval
