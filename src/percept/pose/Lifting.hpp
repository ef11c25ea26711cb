#pragma once
/// Lifting 2D joints to 3D with the depth image (seed thesis, Sec. 4.2.2, Eqs. 4.2-4.4): each
/// joint's depth is the median of the valid depths within a radius ε of its pixel (zeros and
/// NaN ignored), and the joint is unprojected through K⁻¹ at that depth. A joint without valid
/// depth is marked missing, never guessed.

#include "percept/core/Image.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/Skeleton.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace percept::pose {

struct LiftConfig {
    double radius_px = 4.0;     ///< ε of Eq. 4.2, in depth-image pixels
    double min_depth_m = 0.3;   ///< depths outside [min, max] count as invalid
    double max_depth_m = 12.0;
    int min_valid = 3;          ///< fewer valid depths in the disc: the joint is missing
    /// 2D joint uncertainty (pixels, one sigma) of a joint with score 1; it grows as 1 / score.
    double pixel_sigma_px = 2.0;
    /// Axial depth noise sigma(z) = a + b z + c z², metres (defaults: Kinect v2 time of flight,
    /// 1.5 - 0.5 z + 0.3 z² mm, the simulator's model).
    double depth_sigma_a = 1.5e-3, depth_sigma_b = -0.5e-3, depth_sigma_c = 0.3e-3;
    /// Adds the spread of the disc's depths (1.4826 · MAD, the robust sigma) to the axial
    /// variance, so joints on depth edges, where the disc mixes person and background, are
    /// trusted less.
    bool use_spread = true;
    /// What the sensor noise leaves out along the ray: where the joint centre lies behind the
    /// surface the camera sees (body shape, clothes, pose), added to the axial sigma. Without it
    /// a lifted joint claims millimetre depth and the master trusts every camera's depth over the
    /// other cameras' much better lateral measurements.
    double axial_model_sigma_m = 0.06;
    /// On a depth edge the disc mixes the person with what is behind; the person is the nearer
    /// surface. When the sorted depths split at a gap wider than edge_gap_m and the nearer part
    /// holds at least near_fraction of them, the median is taken over the nearer part only.
    /// (An addition to Eq. 4.3, which takes the median of the whole disc.)
    bool prefer_near = true;
    double edge_gap_m = 0.15;
    double near_fraction = 0.2;
    /// The camera sees the skin; the joint centre lies behind it, about a limb radius further
    /// along the ray (anthropometric radii: upper arm 4-5 cm, thigh 7-8 cm). Each lifted joint
    /// is pushed this far along its viewing ray. Face keypoints (nose, eyes, ears) are on the
    /// surface. Set all to 0 for the plain Eq. 4.4.
    std::array<double, kNumJoints> surface_offset_m = {
        0.0, 0.0, 0.0, 0.0, 0.0,     // nose, eyes, ears
        0.05, 0.05, 0.04, 0.04,      // shoulders, elbows
        0.03, 0.03, 0.08, 0.08,      // wrists, hips
        0.05, 0.05, 0.04, 0.04,      // knees, ankles
        0.0};                        // chest (derived from the shoulders)
    /// A joint whose depth differs from the median depth of the skeleton's joints by more than
    /// this is dropped: a 2D joint that landed on something in front of or behind the person
    /// (an occluded joint guessed by the CNN, a hand over a table). 0 disables the check.
    double max_depth_from_median_m = 0.8;
};

/// The median depth (metres) of the valid pixels within radius_px of `pixel`, and how many
/// there were; nullopt below min_valid. `depth_m` holds metres; 0 and NaN are invalid.
struct DepthSample {
    double depth_m = 0;
    double spread_m = 0;  ///< 1.4826 · median absolute deviation
    int count = 0;
};
std::optional<DepthSample> MedianDepth(ImageView<const float> depth_m, const Eigen::Vector2d& pixel,
                                       const LiftConfig& config);
/// The same for 16-bit depth in millimetres (0 = none).
std::optional<DepthSample> MedianDepth(ImageView<const std::uint16_t> depth_mm,
                                       const Eigen::Vector2d& pixel, const LiftConfig& config);

/// Lifts one skeleton to the camera frame. The 2D joints must be in the depth image's pixel
/// frame (registered color, or scaled with ScalePixels). Per-joint covariance: the pixel and
/// depth uncertainties propagated through the unprojection. Confidence = the 2D score.
/// Precondition: intrinsics match the depth image size.
Skeleton3D LiftSkeleton(const Skeleton2D& skeleton, ImageView<const float> depth_m,
                        const Intrinsics& intrinsics, const LiftConfig& config = {});
Skeleton3D LiftSkeleton(const Skeleton2D& skeleton, ImageView<const std::uint16_t> depth_mm,
                        const Intrinsics& intrinsics, const LiftConfig& config = {});

/// Lifts every skeleton; skeletons with fewer than min_joints lifted joints are dropped.
std::vector<Skeleton3D> LiftSkeletons(const std::vector<Skeleton2D>& skeletons,
                                      ImageView<const std::uint16_t> depth_mm,
                                      const Intrinsics& intrinsics, const LiftConfig& config = {},
                                      int min_joints = 1);

/// Scales joint pixels between images of different size (OpenCV's pixel-centre convention).
Skeleton2D ScalePixels(const Skeleton2D& skeleton, double sx, double sy);

}  // namespace percept::pose
