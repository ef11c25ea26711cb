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
#include <vector>

namespace percept::eval {

/// One annotated person, on percept's COCO-17 keypoints (CrowdPose-14's twelve body keypoints
/// map to COCO's; its head top and neck have no COCO counterpart and are left out).
struct AnnotatedPerson {
    std::array<Eigen::Vector2d, kNumCocoJoints> keypoints{};
    std::array<int, kNumCocoJoints> visibility{};  ///< 0 not labelled, 1 occluded, 2 visible
    double area = 0;  ///< the annotation's area, else 0.53 x box area (CrowdPose has none)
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

}  // namespace percept::eval
