#pragma once
/// Joints from a body-part labelling (seed thesis Sec. 3.4.2): blobs of connected pixels per
/// label; the blob tree from the neck, each child blob the largest one within reach of its
/// parent's (the skeleton's size constraints, scaled by the person's height); centroids; and
/// special cases: shoulders, hips and ankles from the ends of the upper arm, thigh and shin where
/// those are seen (measured better than the seed's rules on true labels: shoulders 126–141 mm
/// with the seed's, see docs/skeleton-depth.md), else the seed's rules (shoulders: the chest
/// blob's highest point and its sub-blob within 10 cm; hips: the lower part of the hip blob);
/// elbows (the elbow blob, else the upper-arm point farthest from the shoulder). Mapped to percept's joints (COCO-17 + chest): nose from the
/// front of the head, ears from the head halves, eyes not estimated; every joint with a
/// covariance from its blob's spread and point count so that the master's UKF can weigh it.

#include "percept/core/Image.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/Skeleton.hpp"
#include "percept/core/Transform.hpp"

#include <array>

namespace percept::fusion {

struct JointEstimatorConfig {
    int min_blob_pixels = 12;          ///< smaller blobs are noise
    int smooth_px = 0;                 ///< majority filter over (2 smooth_px + 1)² pixels first (0: none)
    double neighbour_step_m = 0.06;    ///< neighbouring pixels farther apart in depth are not one blob
    double shoulder_radius_m = 0.10;   ///< seed: 10 cm
    double hip_lower_fraction = 0.35;  ///< the hip joint: centroid of the lowest part of the hip blob
    /// Shoulders, hips and ankles from the ends of the limbs where the limb is seen: the limb's
    /// points within this of its point farthest from the next joint down (up for the ankle).
    double limb_end_m = 0.08;
    double nose_depth_m = 0.03;        ///< the nose: head pixels within this of the nearest one
    double base_sigma_m = 0.04;        ///< added to every joint's spread (depth noise, labelling)
    /// Per joint, what a surface centroid misses of a joint inside the body (Shotton's learned
    /// z offset, per joint): {metres away from the camera along the horizontal viewing ray,
    /// metres up}. Zero here; the forest file carries those `percept train body-parts` measured
    /// on true labels, and DepthSkeletonEstimator uses them.
    std::array<std::array<double, 2>, kNumJoints> offsets{};
};

/// What the joint estimation found, for the stats.
struct JointStats {
    int blobs = 0, parts_found = 0, joints = 0, fallbacks = 0;
};

/// The unit horizontal direction from a camera at `eye` to `point` (world frame, z up): the
/// direction joint offsets push along.
Eigen::Vector3d HorizontalRay(const Eigen::Vector3d& eye, const Eigen::Vector3d& point);

/// `depth` (metres, far on the background) and `labels` of one camera with `intrinsics` (pinhole)
/// at pose T_world_cam (world z up). Returns the skeleton in the world frame (joints not found
/// invalid).
Skeleton3D EstimateJoints(const DepthImageF& depth, const LabelImage& labels, const Image<float>* confidence,
                          const Intrinsics& intrinsics, const Isometry3d& T_world_cam, float far_m,
                          const JointEstimatorConfig& config = {}, JointStats* stats = nullptr);

}  // namespace percept::fusion
