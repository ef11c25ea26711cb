#pragma once
/// Baseline B of the seed thesis (Sec. 6.3.1): the pre-processed cloud in a 0.06 m voxel grid,
/// Euclidean clustering of the voxels at 0.10 m, and a random forest on each cluster's oriented
/// bounding box (width, height, depth). It shares the detector's pre-processing (floor removal,
/// outlier removal), so that the comparison is about the patches.
#include "percept/fall/FallDetector.hpp"

#include <array>
#include <vector>

namespace percept::fall {

struct BaselineConfig {
    double voxel_m = 0.06;      ///< Sec. 6.3.1
    double tolerance_m = 0.10;  ///< Sec. 6.3.1
    int min_voxels = 5;         ///< smaller clusters are not classified
    float min_confidence = 0.0f;
};

struct BaselineCandidate {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< floor frame, z = 0
    Obb obb;
    std::array<float, kBaselineFeatureCount> features{};
    float score = 0;
    bool accepted = false;
    std::vector<std::size_t> points;  ///< indices into FallResult::points
};

/// Clusters the points of a segmented result and classifies them with `forest` (a kBaseline
/// model; null: every cluster accepted, score NaN).
std::vector<BaselineCandidate> BaselineDetect(const FallResult& segmented, const BaselineConfig& config,
                                              const FallModel* forest);

}  // namespace percept::fall
