#pragma once
/// The ground plane in a camera's frame: from the calibration (the world floor z = 0) when it is
/// known, else estimated by RANSAC on the lower part of the cloud with a prior on the camera's
/// height and tilt, and tracked over time (seed thesis Sec. 2.3; Munaro & Menegatti 2014).
#include "percept/core/Random.hpp"
#include "percept/core/Transform.hpp"
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace percept::detect {

/// A plane n·p + d = 0 with |n| = 1 and n pointing to the side the camera is on (up), so that
/// Height(p) is the height of p above the floor.
struct Plane {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    double d = 0;
    double Height(const Eigen::Vector3d& p) const { return normal.dot(p) + d; }
    /// The camera's height above the plane (the plane's value at the camera centre).
    double CameraHeight() const { return d; }
    /// The world floor (z = 0) in the frame of a camera at pose T_world_cam.
    static Plane FromCalibration(const Isometry3d& T_world_cam);
};

enum class GroundStatus {
    kCalibrated,  ///< given by the calibration
    kEstimated,   ///< found by RANSAC in this frame
    kTracked,     ///< the previous plane, refined on this frame's floor points
    kNoFloor,     ///< no plane satisfies the prior: no detections in this frame
};
std::string_view ToString(GroundStatus s);

struct GroundPlaneConfig {
    /// Expected camera height above the floor (m); 0: unknown (only the tilt prior applies).
    double camera_height_prior_m = 0;
    double camera_height_tolerance_m = 0.4;  ///< |height - prior| allowed
    /// Largest angle between the floor normal and the camera's up axis (-y), degrees: a camera
    /// looking down at 60° still sees the floor; a wall in front of the camera is rejected.
    double max_tilt_deg = 70;
    double inlier_threshold_m = 0.04;  ///< RANSAC distance threshold
    int iterations = 150;
    /// Hypotheses are drawn from points below the optical axis in the image (the lower part).
    double lower_fraction = 0.5;
    std::size_t min_inliers = 300;  ///< fewer: no floor (PCL: 300 at a 0.06 m voxel)
    std::uint32_t seed = 7;
};

/// RANSAC + least-squares refinement, tracked from frame to frame. Not thread-safe.
class GroundPlaneEstimator {
public:
    explicit GroundPlaneEstimator(GroundPlaneConfig config = {});
    /// `points` (camera frame, metres) with their image rows; `image_height` gives the lower
    /// part. Returns the plane and how it was found; kNoFloor leaves the previous plane
    /// untouched (and it is not used).
    GroundStatus Update(std::span<const Eigen::Vector3f> points, std::span<const int> rows, int image_height);
    const std::optional<Plane>& plane() const { return plane_; }
    void Reset() { plane_.reset(); }
    const GroundPlaneConfig& config() const { return config_; }

private:
    bool Acceptable(const Plane& p) const;
    GroundPlaneConfig config_;
    std::optional<Plane> plane_;
    SplitMix64 rng_;  // the RANSAC hypotheses: the same for the same seed
};

/// The least-squares plane through `points` (normal oriented towards the origin side, i.e. d > 0);
/// nullopt with fewer than 3 points or degenerate ones.
std::optional<Plane> FitPlane(std::span<const Eigen::Vector3f> points);

}  // namespace percept::detect
