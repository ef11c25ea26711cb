#pragma once
/// Single-view detection of people lying on the floor from one depth cloud (Antonello, Carraro
/// et al., IROS 2017; seed thesis Sec. 6.2.1):
///  1. pre-processing: points between the floor and a parallel plane roi_height_m above it;
///     the floor removed with two RANSAC planes, one nearer than floor_split_m and one beyond
///     (robot motion tilts a single estimate); statistical outlier removal (50 neighbours,
///     0.3 std) against ToF flying pixels;
///  2. over-segmentation into VCCS supervoxels (PCL SupervoxelClustering: voxel 0.06, seed
///     0.12, color 0, spatial 1, normal 4);
///  3. 16 features per patch (Features.hpp); 4. classifier 1 (RBF SVM) per patch;
///  5. clusters of positive patches (1.0 m), those dense in negative patches dropped;
///  6. 9 features per cluster; 7. classifier 2 (RBF SVM) → detections.
///
/// The detector works in a floor frame (z up, the floor near z = 0: the robot base frame, or
/// the world for a calibrated camera); it never throws on frame contents: an empty cloud gives
/// status kNoDepth, a view without enough floor kNoFloor, and no detections.
#include "percept/core/PointCloud.hpp"
#include "percept/core/Transform.hpp"
#include "percept/fall/FallModel.hpp"
#include "percept/fall/Features.hpp"

#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace percept::fall {

struct FallDetectorConfig {
    double roi_height_m = 0.7;    ///< Sec. 6.2.1: "a parallel plane with an height of about 0.7 m"
    double max_range_m = 8.0;     ///< farther points are ignored (Kinect v2 noise)
    // Floor removal (two planes).
    double floor_search_m = 0.15;   ///< points this close to the prior floor (z = 0) fit the planes
    double floor_split_m = 3.0;     ///< near / far half, horizontal distance from the camera
    double floor_threshold_m = 0.03;  ///< RANSAC inlier distance; nearer points are floor
    double floor_max_tilt_deg = 10;   ///< a plane tilted more than this from the prior is rejected
    /// The pitch or roll of the camera against the prior floor the pre-filter band allows for
    /// (points within max_range_m * tan(this) more below or above the prior are kept for the
    /// plane fit and the ROI).
    double max_pitch_deg = 5;
    int floor_iterations = 100;
    std::size_t floor_min_points = 200;  ///< fewer candidates in a half: that half uses the other plane
    /// Organized decimation before the outlier removal (1: every pixel). The supervoxels are
    /// 6 cm voxels; every third pixel of a 512x424 Kinect v2 image (fx ~365) is 4.1 cm apart at
    /// 5 m and 6.6 cm at the 8 m limit, so voxels stay filled where people are detected. Chosen
    /// on the validation scenes: as good as stride 2 in ~70 % of the time (docs/results-fall.md).
    int stride = 3;
    // Statistical outlier removal (Sec. 6.2.1).
    int sor_neighbours = 50;
    double sor_std_mul = 0.3;
    /// In an organized cloud the 3D nearest neighbours of a surface point are its image
    /// neighbours: they are searched in a square window of the decimated image. With stride s
    /// the statistic uses sor_neighbours / s^2 neighbours, which cover the same surface as
    /// sor_neighbours pixels at full resolution; the window holds twice as many candidates.
    /// (pcl_stages: PCL's k-d tree search of sor_neighbours on every pixel.)
    // VCCS supervoxels (Sec. 6.2.1).
    double voxel_m = 0.06, seed_m = 0.12;
    double color_importance = 0.0, spatial_importance = 1.0, normal_importance = 4.0;
    int min_patch_points = 10;  ///< smaller patches are not classified
    // Clusters of positive patches (Sec. 6.2.1).
    double cluster_tolerance_m = 1.0;
    /// A cluster whose box is longer than this (0: never) is linked again at half the tolerance,
    /// down to min_split_tolerance_m. Such a cluster is mostly a person and the clutter within
    /// 1 m of them, whose box and centre are no longer the person's; a longer body (1.9 m tall
    /// with the arms above the head: ~2.4 m) stays one cluster at half the tolerance, its
    /// patches being centimetres apart. Not in the seed; chosen on the validation scenes
    /// (docs/results-fall.md lists the values tried).
    double max_cluster_length_m = 2.2;
    double min_split_tolerance_m = 0.25;
    /// Clusters whose positive patches are fewer than this fraction of all the patches in their
    /// box are "dense in negatives" and dropped.
    double min_positive_fraction = 0.3;
    double negative_margin_m = 0.1;  ///< negatives within this of the cluster's box count
    float min_confidence = 0.0f;     ///< classifier 2 score for a detection
    /// Where a candidate is (CandidatePosition): true: the mean of its positive patches'
    /// centroids weighted by their squared classifier-1 scores; false: its box centre (the
    /// seed's). Clutter that classifier 1 calls barely positive and that the 1 m linkage ties to
    /// a person moves the box centre by a metre or more, and a detection that far from the person
    /// is both a miss and a false alarm. (Not in the seed; chosen on validation scenes,
    /// docs/results-fall.md.)
    bool weighted_position = true;
    /// Call PCL's classes with their defaults for floor removal and outlier removal, on every
    /// pixel (the benchmark's reference).
    bool pcl_stages = false;
    /// Keep each patch's points' pixel indices (labelling for training and evaluation).
    bool keep_pixels = false;
};

enum class FallStatus { kOk, kNoDepth, kNoFloor };
std::string_view ToString(FallStatus s);

/// One supervoxel patch. Its points are FallResult::points[begin, end).
struct Patch {
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    PatchFeatures features{};
    float score = 0;  ///< classifier 1 (> 0: part of a lying person)
    bool positive = false;
    std::size_t begin = 0, end = 0;
    std::size_t size() const { return end - begin; }
};

/// A cluster of positive patches, accepted by classifier 2 or not.
struct FallCandidate {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< floor frame, on the floor (z = 0)
    Obb obb;
    ClusterFeatures features{};
    float score = 0;  ///< classifier 2
    bool accepted = false;
    std::vector<int> patches;  ///< indices into FallResult::patches (positive ones)
    int negatives_inside = 0;
};

struct FallStageTimes {
    double preprocess_ms = 0;  ///< all of stage 1; of it:
    double floor_ms = 0, outliers_ms = 0;
    double supervoxels_ms = 0, patch_features_ms = 0, classify_patches_ms = 0;
    double cluster_features_ms = 0, classify_clusters_ms = 0;
    double Total() const {
        return preprocess_ms + supervoxels_ms + patch_features_ms + classify_patches_ms + cluster_features_ms +
               classify_clusters_ms;
    }
    /// Sums and scales every stage (means over frames).
    FallStageTimes& operator+=(const FallStageTimes& o) {
        for (auto m : kStages) this->*m += o.*m;
        return *this;
    }
    FallStageTimes& operator*=(double k) {
        for (auto m : kStages) this->*m *= k;
        return *this;
    }

private:
    static constexpr double FallStageTimes::*kStages[] = {
        &FallStageTimes::preprocess_ms,       &FallStageTimes::floor_ms,
        &FallStageTimes::outliers_ms,         &FallStageTimes::supervoxels_ms,
        &FallStageTimes::patch_features_ms,   &FallStageTimes::classify_patches_ms,
        &FallStageTimes::cluster_features_ms, &FallStageTimes::classify_clusters_ms};
};

struct FallResult {
    FallStatus status = FallStatus::kOk;
    std::vector<Patch> patches;
    std::vector<Eigen::Vector3f> points;  ///< patch points, floor frame with z the height above the fitted floor plane that covers each, grouped by patch
    std::vector<int> pixels;              ///< their pixel indices (with keep_pixels)
    std::vector<FallCandidate> candidates;
    /// Candidates dropped as dense in negatives (not classified), and where they were (floor frame).
    std::size_t dropped_dense_negative = 0;
    std::vector<Eigen::Vector3d> dropped_positions;
    std::size_t valid_points = 0, floor_points = 0, roi_points = 0, outliers = 0;
    /// The floor planes found (z = a x + b y + c in the floor frame) near and far; false when
    /// that half borrowed the other's.
    bool near_floor = false, far_floor = false;
    FallStageTimes times;
    std::size_t Detections() const;
};

/// A segmented cluster of one object (PCD points, finite ones only) in the floor frame the
/// detector's classification stages expect: from a camera optical frame (x right, y down, z
/// forward; the camera roughly level) to x forward, y left, z up, with the floor 1 cm below
/// the lowest points (the 99.5th percentile of y, so a few stray points do not decide); or, with
/// `already_floor_frame`, only the floor moved to z = 0 under the lowest points.
std::vector<Eigen::Vector3f> ClusterToFloorFrame(std::span<const Eigen::Vector3f> points, bool already_floor_frame);

class FallDetector {
public:
    /// Either model may be null: without classifier 1 no patch is positive; without
    /// classifier 2 every candidate cluster is accepted with score NaN. Throws percept::Error
    /// for invalid settings or models of the wrong kind.
    explicit FallDetector(FallDetectorConfig config = {}, std::shared_ptr<const FallModel> patch_model = nullptr,
                          std::shared_ptr<const FallModel> cluster_model = nullptr);
    ~FallDetector();
    FallDetector(FallDetector&&) noexcept;
    FallDetector& operator=(FallDetector&&) noexcept;

    /// All stages. `cloud`: camera frame, organized; `T_floor_cam`: the camera in the floor frame.
    FallResult Detect(const PointCloud& cloud, const Isometry3d& T_floor_cam);
    /// Stages 1-3 only (patches with features, unscored).
    FallResult Segment(const PointCloud& cloud, const Isometry3d& T_floor_cam);
    /// Stages 2-3 on points already pre-processed (floor frame, floor and clutter above 0.7 m
    /// removed), e.g. a segmented cluster. Patch pixels are the points' indices.
    FallResult SegmentPoints(std::span<const Eigen::Vector3f> points_floor);
    /// Stages 4-7 on a segmented result, with this detector's models (replaces its candidates).
    void Classify(FallResult& result) const;

    const FallDetectorConfig& config() const { return config_; }

private:
    void Oversegment(FallResult& r);
    struct Impl;
    FallDetectorConfig config_;
    std::shared_ptr<const FallModel> patch_model_, cluster_model_;
    std::unique_ptr<Impl> impl_;
};

/// Stage 5's grouping: single linkage of the patches `members` (indices into r.patches) on
/// their centroids at cluster_tolerance_m; groups whose box is longer than
/// max_cluster_length_m are linked again at half the tolerance (recursively, down to
/// min_split_tolerance_m). Throws percept::Error for an index out of range.
std::vector<std::vector<int>> GroupPatches(const FallResult& r, const std::vector<int>& members,
                                           const FallDetectorConfig& config);

/// A candidate's location on the floor (z = 0) from its patches (indices into r.patches) and
/// their box: with config.weighted_position the mean of the patch centroids weighted by
/// max(0, score)^2, else (or when no patch scores above 0) the box centre.
Eigen::Vector3d CandidatePosition(const FallResult& r, const std::vector<int>& patches, const Obb& box,
                                  const FallDetectorConfig& config);

}  // namespace percept::fall
