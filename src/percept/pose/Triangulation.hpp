#pragma once
/// Triangulation of joints seen by calibrated RGB-only cameras (no depth): a weighted DLT on
/// undistorted normalized coordinates (Hartley & Zisserman, Multiple View Geometry, Sec. 12.2)
/// starts Gauss-Newton on the reprojection error in pixels, each view weighted by 1 / sigma^2
/// (sigma from the joint's score) and by the Cauchy weight 1 / (1 + (e / c)^2) of its residual
/// e (iteratively reweighted), so one wrong view (a mismatched joint) does not pull the point
/// away; views still reprojecting farther than max_error_px are dropped and the point solved
/// again. The covariance is the inverse of the Gauss-Newton information (calibrated: NEES ~ 3).

#include "percept/core/Intrinsics.hpp"
#include "percept/core/Skeleton.hpp"
#include "percept/core/Transform.hpp"

#include <optional>
#include <vector>

namespace percept::pose {

/// A calibrated camera: intrinsics and its pose in the world (T_world_cam).
struct CalibratedView {
    Intrinsics intrinsics;
    Isometry3d T_world_cam = Isometry3d::Identity();
};

struct TriangulationConfig {
    int iterations = 10;          ///< IRLS rounds after the first DLT
    double cauchy_scale_px = 8.0; ///< c of w = 1 / (1 + (e / c)²), reprojection error e in px
    double pixel_sigma_px = 3.0;  ///< 2D noise of a joint with score 1 (for the covariance)
    double max_error_px = 25.0;   ///< after refinement, views reprojecting farther are dropped
    int min_views = 2;
};

struct Observation {
    int view = 0;                 ///< index into the views
    Eigen::Vector2d pixel;
    double score = 1.0;           ///< weight of this observation
};

struct TriangulatedPoint {
    Eigen::Vector3d position;     ///< world frame, metres
    Eigen::Matrix3d covariance;   ///< from the reprojection Jacobians (Gauss-Newton)
    double rms_error_px = 0;      ///< over the views kept
    double mean_score = 0;        ///< of the views kept
    int views_used = 0;
};

/// nullopt with fewer than min_views consistent views, or when the point is behind a camera.
std::optional<TriangulatedPoint> TriangulatePoint(const std::vector<CalibratedView>& views,
                                                  const std::vector<Observation>& observations,
                                                  const TriangulationConfig& config = {});

/// One person seen in several views: skeletons[i] is the person in views[i] (an empty skeleton
/// for a view that does not see them). Returns the world-frame skeleton; joints seen in fewer
/// than min_views consistent views are missing.
Skeleton3D TriangulateSkeleton(const std::vector<CalibratedView>& views,
                               const std::vector<Skeleton2D>& skeletons,
                               const TriangulationConfig& config = {});

}  // namespace percept::pose
