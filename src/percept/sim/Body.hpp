#pragma once
/// An articulated human body on the COCO-17 joint model: proportions, pose, forward kinematics
/// and the volumetric surface (capsules and ellipsoids) that the renderer draws.
///
/// Proportions follow the anthropometric segment ratios of Drillis & Contini (as tabulated by
/// Winter, "Biomechanics and Motor Control of Human Movement"): segment lengths as fractions of
/// the stature H, e.g. thigh 0.245 H, shank 0.246 H, upper arm 0.186 H, forearm 0.146 H,
/// shoulder height 0.818 H, biacromial width 0.259 H.

#include "percept/core/BodyParts.hpp"
#include "percept/core/Skeleton.hpp"
#include "percept/sim/Shapes.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace percept::sim {

/// Body-part labels of the label images (core/BodyParts.hpp; 0: not a person).
using percept::BodyPart;
using percept::BodyPartName;
using percept::kNumBodyParts;

/// One person's proportions. Lengths in metres.
struct BodyShape {
    double height_m = 1.75;
    double limb_scale = 1.0;  ///< arm and leg length factor (about 0.95..1.05)
    double girth = 1.0;       ///< radius factor (about 0.85..1.25)

    /// A plausible random shape: height uniform in [min_h, max_h], limbs ±5 %, girth 0.85..1.25.
    static BodyShape Random(std::uint64_t seed, double min_h = 1.5, double max_h = 1.95);
};

/// Joint angles (radians) of one side's limbs.
struct LimbAngles {
    double shoulder_flex = 0, shoulder_abd = 0, elbow_flex = 0;
    double hip_flex = 0, hip_abd = 0, knee_flex = 0, ankle_flex = 0;
};

/// A pose: where the pelvis is, and the joint angles. Body frame: x forward, y left, z up,
/// origin at the hip-joint midpoint.
struct BodyPose {
    Eigen::Isometry3d T_world_pelvis = Eigen::Isometry3d::Identity();
    double spine_pitch = 0, spine_roll = 0, spine_yaw = 0;  ///< forward bend, side bend, twist
    double head_pitch = 0, head_yaw = 0;
    LimbAngles left, right;

    /// Blend of two poses: angles linearly, the root by slerp.
    static BodyPose Blend(const BodyPose& a, const BodyPose& b, double s);
};

/// A primitive of the body surface with its label.
struct BodyShapePart {
    Shape shape;
    BodyPart part = BodyPart::kNone;
    /// Capsules: label of the region within `end_radius` of end b (elbow, knee); else kNone.
    BodyPart end_part = BodyPart::kNone;
    float end_radius = 0.0f;
    /// Ellipsoids split into left/right halves by the body's lateral axis: the part for y < 0.
    BodyPart right_part = BodyPart::kNone;
    Eigen::Vector3f lateral = Eigen::Vector3f::UnitY();  ///< the body's left, in the shape's frame
    int color_slot = 0;  ///< 0 skin, 1 hair, 2 shirt, 3 trousers, 4 shoes
};

/// The body at one instant: world joints and surface.
struct BodyState {
    Skeleton3D joints;                    ///< COCO-17 + chest, world frame, all valid
    Eigen::Vector3d head_top = Eigen::Vector3d::Zero();
    std::vector<BodyShapePart> parts;     ///< world frame
    double lowest_z = 0;                  ///< lowest surface point (before ground contact)
};

/// Forward kinematics: the joints and surface of `shape` in `pose`. With `ground_contact`, the
/// body is shifted vertically so that its lowest surface point touches z = 0 (standing, walking,
/// sitting on the floor-level feet, lying).
BodyState Pose(const BodyShape& shape, const BodyPose& pose, bool ground_contact = true);

}  // namespace percept::sim
