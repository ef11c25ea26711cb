#pragma once
/// The frontal view and the virtual depth image of a person (seed thesis Sec. 3.3.3 and 3.4.1).
///
/// Frontal view (Eq. 3.4–3.8): the principal axis v̂ of the person's points projected on the
/// floor is the shoulder line; the person is rotated about the world z axis and centred (the
/// centroid's x, y to 0) so that they face a virtual camera on the −y side. The seed's
/// θ = arccos(v̂·u_x) loses the sign of the rotation and which of the two normals of v̂ the
/// person faces: here θ = atan2 of the facing direction, and the facing is chosen by a cue
/// (FacingCue): the track's velocity, the previous frame's facing, or the side the feet point to.
///
/// Virtual depth image (Eq. 3.9–3.10): the frontal points projected into a pinhole camera with
/// the reference camera's intrinsics, `distance_m` in front of the person at `height_m`, looking
/// horizontally; z-buffered; empty pixels between valid ones within `hole_fill_px` take the
/// nearest valid pixel's depth (and label), the rest the far value.

#include "percept/core/Image.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/Transform.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace percept::fusion {

struct VirtualViewConfig {
    double distance_m = 3.0;  ///< virtual camera's distance in front of the person
    double height_m = 1.0;    ///< its height above the floor (it looks horizontally)
    int hole_fill_px = 3;     ///< t of Eq. 3.10
    float far_m = 10.0f;      ///< the far value of Eq. 3.10 (the seed's 10000 mm)
    /// Fewer points than this: no frontal view (the PCA of a handful of points is noise).
    int min_points = 50;
};

/// How the side a person faces was chosen.
enum class FacingCue : std::uint8_t { kVelocity, kFeet, kPrevious, kHint, kNone };
std::string_view ToString(FacingCue cue);

struct FrontalFrame {
    Isometry3d T_frontal_world = Isometry3d::Identity();  ///< M of Eq. 3.4
    Eigen::Vector2d facing = Eigen::Vector2d::UnitX();    ///< world x, y unit vector the person faces
    Eigen::Vector2d axis = Eigen::Vector2d::UnitY();      ///< v̂, the shoulder line
    double theta = 0;                                     ///< rotation about world z (rad)
    double elongation = 1;  ///< major / minor standard deviation of the footprint (1: round)
    double major_sigma_m = 0;  ///< standard deviation of the footprint along v̂
    FacingCue cue = FacingCue::kNone;
};

/// What the facing may be decided by, best first: a velocity (world x, y, m/s) above
/// `min_speed_mps`, the previous facing, the feet, a hint (e.g. towards the reference camera).
struct FacingHints {
    std::optional<Eigen::Vector2d> velocity;
    double min_speed_mps = 0.3;
    std::optional<Eigen::Vector2d> previous;
    std::optional<Eigen::Vector2d> hint;
    bool use_feet = true;
    /// A velocity or previous facing that decides gives the facing direction itself (not only
    /// which normal of the footprint's axis): see docs/skeleton-depth.md for what each measured.
    bool direction_from_cue = true;
};

/// Where a person's motion is measured for the velocity cue: the mean x, y of their world points
/// at most `max_z_m` above the floor (legs and hips: an arm raised forward, a bend or
/// straightening up moves the whole body's centroid by tens of centimetres, faster than the
/// 0.3 m/s a velocity cue needs, but not the legs), or of all their points when fewer than
/// `min_points` are that low (legs hidden). nullopt without finite points.
std::optional<Eigen::Vector2d> MotionCentre(std::span<const Eigen::Vector3f> points, const Isometry3d& T_world_points,
                                            double max_z_m = 0.8, int min_points = 20);

/// One person's facing cues over time: the motion centre's smoothed velocity and the last
/// facing chosen, what the next frame's FrontalTransform is told.
struct FacingMemory {
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();  ///< motion centre at `t_s`
    std::optional<Eigen::Vector2d> velocity;       ///< m/s, exponentially smoothed
    std::optional<Eigen::Vector2d> facing;         ///< the last facing chosen (world x, y)
    double t_s = 0;          ///< when the centre was last seen
    double facing_t_s = 0;   ///< when `facing` was chosen
    bool started = false;
};

struct FacingMemoryConfig {
    double tau_s = 0.15;         ///< time constant of the velocity's exponential average
    double max_gap_s = 0.5;      ///< a longer gap restarts the velocity
    double keep_facing_s = 2.0;  ///< a facing older than this is forgotten (kept across shorter gaps)
};

/// Moves `m` to the motion centre `xy` seen at `t_s` and returns this frame's hints: the
/// velocity (the exponential average of the centre's displacement per second) and the previous
/// facing. Call RememberFacing with the frame's result afterwards.
FacingHints AdvanceFacing(FacingMemory& m, const Eigen::Vector2d& xy, double t_s, const FacingMemoryConfig& config = {});
/// Keeps the facing a frontal view chose (not when no cue decided it).
void RememberFacing(FacingMemory& m, const FrontalFrame& f);

/// Eq. 3.4–3.8 on world-frame points (floor at z = 0). nullopt with fewer than
/// config.min_points finite points.
std::optional<FrontalFrame> FrontalTransform(std::span<const Eigen::Vector3f> points_world, const FacingHints& hints,
                                             const VirtualViewConfig& config = {});

/// True when a person at `position` (world) facing `facing` (world x, y) shows their back to a
/// camera at `camera` (world): the single-view images are then flipped left-right before the
/// forest sees them, so that the person's left is always on the image's right (the frontal
/// convention the forest is trained on).
bool SeenFromBehind(const Eigen::Vector2d& facing, const Eigen::Vector3d& position, const Eigen::Vector3d& camera);
/// Mirrors an image left-right in place.
void FlipHorizontal(LabelImage& image);
void FlipHorizontal(Image<float>& image);

/// The virtual camera's pose in the frontal frame: at (0, −distance, height), optical axis +y.
Isometry3d VirtualCameraPose(const VirtualViewConfig& config);

/// A rendered depth image (metres; far_m on the background) and, when the points carried labels,
/// the label of the point each pixel shows.
struct VirtualImage {
    DepthImageF depth;
    LabelImage labels;
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  ///< bounding box of the foreground (x1 < x0: empty)
    std::size_t points = 0, filled = 0;    ///< pixels set by points, and by the hole filling
    bool empty() const { return x1 < x0; }
};

/// Renders points (in the frame T_cam_points maps from) into a camera with `intrinsics` (its
/// distortion is ignored: a virtual camera is a pinhole). `labels`, when not empty, has one label
/// per point. Reuses `out`'s buffers.
void RenderDepth(std::span<const Eigen::Vector3f> points, std::span<const std::uint8_t> labels, const Intrinsics& intrinsics,
                 const Isometry3d& T_cam_points, const VirtualViewConfig& config, VirtualImage& out);

}  // namespace percept::fusion
