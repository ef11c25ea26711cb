#pragma once
/// The depth-only skeleton of one person (seed thesis chapter 3): the person's points from every
/// camera that sees them, fused in the world frame with ICP (Eq. 3.1–3.3), turned to a frontal
/// view (Eq. 3.4–3.8), rendered into a virtual depth image (Eq. 3.9–3.10), labelled by the
/// body-part forest, and turned into joints (Sec. 3.4.2) back in the world frame.
///
/// The single-view path labels one camera's own depth image with everything but the person set
/// to the far value (the seed's "single view with people detection"). Neither path throws on
/// frame contents: a result with a status says what went wrong.

#include "percept/core/Image.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/PointCloud.hpp"
#include "percept/core/Skeleton.hpp"
#include "percept/core/Transform.hpp"
#include "percept/fusion/BodyPartForest.hpp"
#include "percept/fusion/FrontalView.hpp"
#include "percept/fusion/Icp.hpp"
#include "percept/fusion/Joints.hpp"

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace percept::fusion {

/// One camera's points of one person (its detector's cluster), in that camera's frame.
struct PersonView {
    std::string camera_id;
    Isometry3d T_world_cam = Isometry3d::Identity();
    Intrinsics intrinsics;
    std::vector<Eigen::Vector3f> points_cam;
};

/// The points of each of `people` persons (mask label p + 1, as detect::DetectResult::mask) of an
/// organized cloud whose mask is `mask` (the same size), in the cloud's frame, in one pass.
/// Empty lists when the sizes differ.
std::vector<std::vector<Eigen::Vector3f>> MaskedPoints(const PointCloud& cloud, const LabelImage& mask, std::size_t people);

struct DepthSkeletonConfig {
    VirtualViewConfig view;
    IcpConfig icp;
    bool icp_enabled = true;
    JointEstimatorConfig joints;
    /// Take the joint offsets from the forest file (measured at training) instead of joints.offsets.
    bool use_forest_offsets = true;
    int stride = 1;          ///< forest on every stride-th pixel (1: all)
    int min_points = 150;    ///< fewer person points: no skeleton
    int min_joints = 6;      ///< fewer joints found: no skeleton (status kTooFewJoints)
    /// A view whose points' centroid lies farther than this (floor distance) from the median of
    /// the views' centroids holds someone else too (a detector's merged cluster): it is left out.
    double max_view_offset_m = 0.35;
    /// A footprint wider than this (standard deviation along its main axis) is not one person
    /// (two people touching): refused rather than a chimera skeleton. A person with both arms
    /// stretched out measures about 0.35 m.
    double max_footprint_sigma_m = 0.45;
    /// Fused path: when the shoulders and hips the forest found turn the person more than this
    /// (degrees, below 90) away from the facing the cue gave, the frontal view is rendered and
    /// labelled once more at the facing they give (0: never). Chosen on dark-2cam and
    /// office-4cam (docs/results-skeleton.md).
    double refine_facing_deg = 25;
    /// Fused path: when every camera used is behind the person (they saw only the back), the
    /// virtual camera looks at the back and the forest labels the mirror image (`flipped`), as
    /// for a single view of a back; false: always from the front. Chosen on dark-2cam.
    bool back_views = true;
};

enum class DepthSkeletonStatus : std::uint8_t { kOk, kNoPoints, kNoFrontalView, kEmptyImage, kTooFewJoints, kNotOnePerson };
std::string_view ToString(DepthSkeletonStatus status);

struct DepthSkeletonResult {
    DepthSkeletonStatus status = DepthSkeletonStatus::kNoPoints;
    Skeleton3D skeleton;  ///< world frame; valid joints only when status is kOk
    int cameras = 0;      ///< views that contributed points
    int icp_accepted = 0, icp_refused = 0;
    int views_left_out = 0;  ///< views too far from the others (max_view_offset_m)
    std::vector<IcpResult> icp;  ///< per fused view after the first
    FrontalFrame frontal;
    VirtualImage image;          ///< the (virtual) depth image the forest labelled
    LabelImage labels;           ///< the forest's labels
    Image<float> confidence;
    Intrinsics intrinsics;       ///< of `image`
    Isometry3d T_world_image = Isometry3d::Identity();  ///< pose of the (virtual) camera
    JointStats joints;
    bool single_view = false;
    bool flipped = false;  ///< a back (single view, or fused from cameras all behind): labelled as its mirror image
    bool facing_refined = false;  ///< fused path: labelled again at the facing of its own joints
    bool ok() const { return status == DepthSkeletonStatus::kOk; }
};

class DepthSkeletonEstimator {
public:
    /// Throws percept::Error for a null or empty forest or invalid settings.
    DepthSkeletonEstimator(std::shared_ptr<const BodyPartForest> forest, DepthSkeletonConfig config = {});

    /// The multi-view skeleton at the depth level: all views fused (ICP onto the reference view's
    /// points, then onto the growing fused cloud), frontal view, virtual image at the reference
    /// view's intrinsics. One view is allowed (it is then warped alone; `single_view` is set).
    DepthSkeletonResult EstimateFused(std::span<const PersonView> views, const FacingHints& hints,
                                      std::size_t reference = 0) const;
    /// One view's own masked depth image, no warp.
    DepthSkeletonResult EstimateSingle(const PersonView& view, const FacingHints& hints) const;
    /// The forest on a whole depth image (no people detection), joints from the labelled pixels
    /// inside `window` (x0, y0, x1, y1): the seed's row [12] of Table 3.1.
    DepthSkeletonResult EstimateWholeImage(const DepthImageF& depth, const Intrinsics& intrinsics,
                                           const Isometry3d& T_world_cam, const std::array<int, 4>& window,
                                           const FacingHints& hints) const;

    const DepthSkeletonConfig& config() const { return config_; }
    const BodyPartForest& forest() const { return *forest_; }

private:
    void LabelAndJoints(DepthSkeletonResult& r) const;
    std::shared_ptr<const BodyPartForest> forest_;
    DepthSkeletonConfig config_;
};

}  // namespace percept::fusion
