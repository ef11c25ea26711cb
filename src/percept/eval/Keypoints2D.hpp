#pragma once
/// 2D pose accuracy on real photos with COCO-style keypoint annotations (COCO, OCHuman,
/// CrowdPose): people matched at OKS >= 0.5 the way COCO's evaluation matches them, the mean
/// OKS of the matches, people drawn twice and detections of nobody annotated.
#include "percept/core/Image.hpp"
#include "percept/core/Skeleton.hpp"

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace percept::eval {

/// One annotated person, on percept's COCO-17 keypoints (CrowdPose-14's twelve body keypoints
/// map to COCO's; its head top and neck have no COCO counterpart and are left out).
struct AnnotatedPerson {
    std::array<Eigen::Vector2d, kNumCocoJoints> keypoints{};
    std::array<int, kNumCocoJoints> visibility{};  ///< 0 not labelled, 1 occluded, 2 visible
    double area = 0;  ///< the annotation's area, else 0.53 x box area (CrowdPose has none)
    Eigen::Vector4d box = Eigen::Vector4d::Zero();  ///< the annotation's bbox: x, y, width, height (pixels)
    int labelled = 0; ///< keypoints with visibility > 0
};

struct AnnotatedImage {
    std::filesystem::path file;  ///< next to the annotation file
    int width = 0, height = 0;
    std::vector<AnnotatedPerson> people;  ///< only people with at least one labelled keypoint
};

/// Reads a COCO-style keypoint annotation file (17 COCO keypoints, or the 14 of CrowdPose).
/// Throws percept::Error naming the file and the problem.
std::vector<AnnotatedImage> LoadKeypointAnnotations(const std::filesystem::path& json);

/// COCO's object keypoint similarity of a detection to an annotated person: the mean over the
/// labelled keypoints of exp(−d² / (2 area (2σ)²)), σ COCO's per-keypoint constants; a
/// keypoint the detection lacks counts 0.
double Oks(const AnnotatedPerson& truth, const Skeleton2D& detection);

struct KeypointScore {
    std::size_t annotated = 0;   ///< annotated people
    std::size_t detections = 0;  ///< poses output
    std::size_t matched = 0;     ///< annotated people matched at OKS >= min_oks
    std::size_t duplicates = 0;  ///< poses whose best match (>= min_oks) was already taken: drawn twice
    std::size_t unmatched = 0;   ///< poses near no annotated person (unannotated people, or false)
    double oks_sum = 0;          ///< over the matches
    double MeanOks() const { return matched ? oks_sum / double(matched) : 0.0; }
    KeypointScore& operator+=(const KeypointScore& o);
};

/// COCO's greedy matching: poses by descending score, each to the unmatched annotated person
/// of highest OKS at or above `min_oks`.
KeypointScore ScoreImage(const AnnotatedImage& truth, const std::vector<Skeleton2D>& poses, double min_oks = 0.5);

struct ImageScore {
    std::filesystem::path file;
    int width = 0, height = 0;
    KeypointScore score;
    double seconds = 0;  ///< the estimator's wall time on this image
};
/// Runs `estimate` on every image of an annotation file and scores each. Throws
/// percept::Error for an unreadable annotation file or image.
std::vector<ImageScore> ScoreEstimator(const std::filesystem::path& annotations,
                                       const std::function<std::vector<Skeleton2D>(const ColorImage&)>& estimate,
                                       double min_oks = 0.5);

/// One annotated set: a folder holding COCO-style .json files and their images.
struct Pose2dSet {
    std::string name;  ///< the folder's name
    std::vector<ImageScore> images;
    KeypointScore total;
};
/// A photo whose people were counted by eye, and how many the estimator found.
struct CountedPhoto {
    std::filesystem::path photo;
    int people = 0;
    std::size_t found = 0;
};
struct Pose2dReport {
    std::vector<Pose2dSet> sets;  ///< in name order; folders without a .json are left out
    KeypointScore total;
    std::size_t images = 0;
    double seconds = 0;  ///< the estimator's wall time over all images
    std::vector<CountedPhoto> counted;
    double MsPerImage() const { return images ? 1000 * seconds / double(images) : 0.0; }
};
/// The annotated sets under `data`: each sub-folder holding COCO-style .json files, in name
/// order, with its .json files in name order. Folders without one are left out.
std::vector<std::pair<std::string, std::vector<std::filesystem::path>>> Pose2dSets(const std::filesystem::path& data);
using Estimate2D = std::function<std::vector<Skeleton2D>(const ColorImage&)>;
/// Scores `estimate` on every set under `data` (`percept eval pose2d`) and counts the people it
/// finds in `counted` (photo, people counted by eye). Throws percept::Error when `data` holds
/// no set, or for an unreadable file.
Pose2dReport RunPose2d(const std::filesystem::path& data, const Estimate2D& estimate,
                       const std::vector<std::pair<std::filesystem::path, int>>& counted = {}, double min_oks = 0.5);
/// The report's table (per image, per set, all) and the counted photos, as Markdown.
std::string Pose2dMarkdown(const Pose2dReport& report);

}  // namespace percept::eval
