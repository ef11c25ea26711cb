#pragma once
/// Features of the fallen-person detector (seed thesis Tables 6.1 and 6.2), computed in a floor
/// frame: z up, the floor at z = 0 (the robot base frame or the world).
#include <Eigen/Core>

#include <array>
#include <span>

namespace percept::fall {

/// A floor-aligned oriented bounding box: the horizontal axes from the principal directions
/// of the points' footprint, z vertical. size = (width: the long horizontal side, depth: the
/// short horizontal side, height).
struct Obb {
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    double yaw = 0;  ///< direction of the width axis, radians from the x axis
    Eigen::Vector3d size = Eigen::Vector3d::Zero();
    /// True when (x, y) lies inside the footprint grown by `margin` on every side.
    bool ContainsXy(const Eigen::Vector2d& p, double margin) const;
};

/// The box of `points` (at least one point).
Obb FloorAlignedObb(std::span<const Eigen::Vector3f> points);

constexpr int kPatchFeatureCount = 16;
constexpr int kClusterFeatureCount = 9;
constexpr int kBaselineFeatureCount = 3;
using PatchFeatures = std::array<float, kPatchFeatureCount>;
using ClusterFeatures = std::array<float, kClusterFeatureCount>;

/// Table 6.1 for one patch: scatter-matrix eigenvalues l0 <= l1 <= l2 (of the covariance, m^2)
/// give compactness l0, planarity l1 - l0, linearity l2 - l1; the angle of the voxel normals
/// with the floor plane's normal (mean, std; radians in [0, pi/2]); the height of the top and
/// of the bottom point; the OBB's width, height, depth; its frontal (w*h), lateral (d*h) and
/// upper (w*d) face areas; elongations h/w, d/w, h/d. Without `normals` the angle is that of the
/// patch's own plane (smallest eigenvector), std 0. Finite for any non-empty set of points.
PatchFeatures ComputePatchFeatures(std::span<const Eigen::Vector3f> points, std::span<const Eigen::Vector3f> normals);

/// Table 6.2 for one cluster: OBB width, height, depth; number and fraction of positive
/// patches; a 4-bin histogram of the positive patches' SVM scores ([0, .25), [.25, .5),
/// [.5, 1), [1, inf)).
ClusterFeatures ComputeClusterFeatures(const Obb& obb, int positive_patches, double positive_fraction,
                                       std::span<const float> positive_scores);

}  // namespace percept::fall
