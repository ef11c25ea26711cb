#include "percept/sim/Body.hpp"

#include "percept/core/Random.hpp"

#include <algorithm>
#include <cmath>

namespace percept::sim {

namespace {

using Eigen::AngleAxisd;
using Eigen::Matrix3d;
using Eigen::Vector3d;


Matrix3d Rx(double a) { return AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix(); }
Matrix3d Ry(double a) { return AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }
Matrix3d Rz(double a) { return AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }

// Segment lengths and radii for one body (metres).
struct Dimensions {
    double thigh, shin, ankle_h, foot_fwd, heel, hip_half, spine, shoulder_half, upper_arm,
        forearm, hand, neck;
    double r_thigh, r_shin, r_foot, r_upper_arm, r_forearm, r_hand, r_neck;
    Vector3d chest_radii, abdomen_radii, head_radii;
    double s;  // stature scale relative to 1.75 m
};

Dimensions Measure(const BodyShape& b) {
    const double H = b.height_m, L = b.limb_scale, g = b.girth;
    Dimensions d{};
    d.s = H / 1.75;
    d.thigh = 0.245 * H * L;
    d.shin = 0.246 * H * L;
    d.ankle_h = 0.039 * H;
    d.foot_fwd = 0.115 * H;
    d.heel = 0.035 * H;
    d.hip_half = 0.055 * H;
    // Hip joints sit at thigh + shin + ankle height; shoulders at 0.818 H.
    d.spine = 0.818 * H - (0.530 * H);
    d.shoulder_half = 0.115 * H;
    d.upper_arm = 0.186 * H * L;
    d.forearm = 0.146 * H * L;
    d.hand = 0.09 * H;
    d.neck = 0.117 * H;
    d.r_thigh = 0.075 * d.s * g;
    d.r_shin = 0.050 * d.s * g;
    d.r_foot = 0.035 * d.s * std::sqrt(g);
    d.r_upper_arm = 0.045 * d.s * g;
    d.r_forearm = 0.037 * d.s * g;
    d.r_hand = 0.030 * d.s;
    d.r_neck = 0.055 * d.s * g;
    d.chest_radii = Vector3d(0.11 * g, 0.17 * std::sqrt(g), 0.17) * d.s;
    d.abdomen_radii = Vector3d(0.11 * g, 0.16 * std::sqrt(g), 0.15) * d.s;
    d.head_radii = Vector3d(0.10, 0.078, 0.115) * d.s;
    return d;
}

Eigen::Vector3f F(const Vector3d& v) { return v.cast<float>(); }

}  // namespace


BodyShape BodyShape::Random(std::uint64_t seed, double min_h, double max_h) {
    Rng rng(seed);
    BodyShape s;
    s.height_m = rng.Uniform(min_h, max_h);
    s.limb_scale = rng.Uniform(0.95, 1.05);
    s.girth = rng.Uniform(0.85, 1.25);
    return s;
}

BodyPose BodyPose::Blend(const BodyPose& a, const BodyPose& b, double s) {
    auto lerp = [s](double x, double y) { return x + s * (y - x); };
    auto limb = [&](const LimbAngles& x, const LimbAngles& y) {
        return LimbAngles{lerp(x.shoulder_flex, y.shoulder_flex), lerp(x.shoulder_abd, y.shoulder_abd),
                          lerp(x.elbow_flex, y.elbow_flex),       lerp(x.hip_flex, y.hip_flex),
                          lerp(x.hip_abd, y.hip_abd),             lerp(x.knee_flex, y.knee_flex),
                          lerp(x.ankle_flex, y.ankle_flex)};
    };
    BodyPose p;
    p.T_world_pelvis = Interpolate(a.T_world_pelvis, b.T_world_pelvis, s);
    p.spine_pitch = lerp(a.spine_pitch, b.spine_pitch);
    p.spine_roll = lerp(a.spine_roll, b.spine_roll);
    p.spine_yaw = lerp(a.spine_yaw, b.spine_yaw);
    p.head_pitch = lerp(a.head_pitch, b.head_pitch);
    p.head_yaw = lerp(a.head_yaw, b.head_yaw);
    p.left = limb(a.left, b.left);
    p.right = limb(a.right, b.right);
    return p;
}

BodyState Pose(const BodyShape& shape, const BodyPose& pose, bool ground_contact) {
    const Dimensions d = Measure(shape);
    const Isometry3d& P = pose.T_world_pelvis;
    const Matrix3d R_pelvis = P.linear();
    const Vector3d o = P.translation();
    // Spine frame: pelvis rotated by twist, side bend and forward bend.
    const Matrix3d R_spine = R_pelvis * Rz(pose.spine_yaw) * Rx(pose.spine_roll) * Ry(pose.spine_pitch);
    const Vector3d up = R_spine.col(2);
    const Vector3d neck_base = o + d.spine * up;
    const Matrix3d R_head = R_spine * Rz(pose.head_yaw) * Ry(pose.head_pitch);
    const Vector3d head_c = neck_base + R_head * Vector3d(0.02 * d.s, 0, d.neck);

    BodyState st;
    Skeleton3D& j = st.joints;
    auto set = [&j](Joint joint, const Vector3d& p) {
        j[joint].position = p;
        j[joint].valid = true;
        j[joint].confidence = 1.0f;
        j[joint].covariance.setZero();
    };
    set(Joint::kNose, head_c + R_head * (Vector3d(0.105, 0, -0.02) * d.s));
    set(Joint::kLeftEye, head_c + R_head * (Vector3d(0.085, 0.032, 0.012) * d.s));
    set(Joint::kRightEye, head_c + R_head * (Vector3d(0.085, -0.032, 0.012) * d.s));
    set(Joint::kLeftEar, head_c + R_head * (Vector3d(0.0, 0.075, 0.0) * d.s));
    set(Joint::kRightEar, head_c + R_head * (Vector3d(0.0, -0.075, 0.0) * d.s));
    st.head_top = head_c + R_head * Vector3d(0, 0, d.head_radii.z());

    struct Side {
        double sign;
        const LimbAngles* a;
        Joint shoulder, elbow, wrist, hip, knee, ankle;
        BodyPart upper, elbow_part, fore, hand, thigh, knee_part, shin, foot;
    };
    const Side sides[2] = {
        {+1, &pose.left, Joint::kLeftShoulder, Joint::kLeftElbow, Joint::kLeftWrist, Joint::kLeftHip,
         Joint::kLeftKnee, Joint::kLeftAnkle, BodyPart::kUpperArmLeft, BodyPart::kElbowLeft,
         BodyPart::kForearmLeft, BodyPart::kHandLeft, BodyPart::kThighLeft, BodyPart::kKneeLeft,
         BodyPart::kShinLeft, BodyPart::kFootLeft},
        {-1, &pose.right, Joint::kRightShoulder, Joint::kRightElbow, Joint::kRightWrist,
         Joint::kRightHip, Joint::kRightKnee, Joint::kRightAnkle, BodyPart::kUpperArmRight,
         BodyPart::kElbowRight, BodyPart::kForearmRight, BodyPart::kHandRight, BodyPart::kThighRight,
         BodyPart::kKneeRight, BodyPart::kShinRight, BodyPart::kFootRight}};

    auto capsule = [&st](const Vector3d& a, const Vector3d& b, double r, BodyPart part,
                         BodyPart end_part, double end_r, int slot) {
        BodyShapePart p;
        p.shape = MakeCapsule(F(a), F(b), static_cast<float>(r));
        p.part = part;
        p.end_part = end_part;
        p.end_radius = static_cast<float>(end_r);
        p.color_slot = slot;
        st.parts.push_back(p);
    };
    for (const Side& sd : sides) {
        const LimbAngles& a = *sd.a;
        // Arm: hangs along -z of the spine frame; flexion raises it forward, abduction sideways.
        const Vector3d sh = neck_base + R_spine * Vector3d(0, sd.sign * d.shoulder_half, -0.03 * d.s);
        const Matrix3d R_upper = R_spine * Ry(-a.shoulder_flex) * Rx(sd.sign * a.shoulder_abd);
        const Vector3d el = sh + R_upper * Vector3d(0, 0, -d.upper_arm);
        const Matrix3d R_fore = R_upper * Ry(-a.elbow_flex);
        const Vector3d wr = el + R_fore * Vector3d(0, 0, -d.forearm);
        const Vector3d hand_end = wr + R_fore * Vector3d(0, 0, -d.hand + d.r_hand);
        set(sd.shoulder, sh);
        set(sd.elbow, el);
        set(sd.wrist, wr);
        capsule(sh, el, d.r_upper_arm, sd.upper, sd.elbow_part, 0.07 * d.s, 2);
        capsule(wr, el, d.r_forearm, sd.fore, sd.elbow_part, 0.05 * d.s, 2);
        capsule(wr, hand_end, d.r_hand, sd.hand, BodyPart::kNone, 0, 0);
        // Leg: hangs along -z of the pelvis frame; flexion swings it forward, knee bends back.
        const Vector3d hip = o + R_pelvis * Vector3d(0, sd.sign * d.hip_half, 0);
        const Matrix3d R_thigh = R_pelvis * Ry(-a.hip_flex) * Rx(sd.sign * a.hip_abd);
        const Vector3d knee = hip + R_thigh * Vector3d(0, 0, -d.thigh);
        const Matrix3d R_shin = R_thigh * Ry(a.knee_flex);
        const Vector3d ankle = knee + R_shin * Vector3d(0, 0, -d.shin);
        const Matrix3d R_foot = R_shin * Ry(-a.ankle_flex);
        const Vector3d toe = ankle + R_foot * Vector3d(d.foot_fwd, 0, -d.ankle_h + d.r_foot);
        const Vector3d heel = ankle + R_foot * Vector3d(-d.heel, 0, -d.ankle_h + d.r_foot);
        set(sd.hip, hip);
        set(sd.knee, knee);
        set(sd.ankle, ankle);
        capsule(hip, knee, d.r_thigh, sd.thigh, sd.knee_part, 0.08 * d.s, 3);
        capsule(ankle, knee, d.r_shin, sd.shin, sd.knee_part, 0.06 * d.s, 3);
        capsule(heel, toe, d.r_foot, sd.foot, BodyPart::kNone, 0, 4);
        capsule(ankle, heel + 0.3 * (toe - heel), d.r_foot, sd.foot, BodyPart::kNone, 0, 4);
    }
    j.DeriveChest();

    auto ellipsoid = [&st](const Vector3d& c, const Matrix3d& R, const Vector3d& radii,
                           BodyPart left, BodyPart right, int slot) {
        BodyShapePart p;
        p.shape = MakeEllipsoid(F(c), R.cast<float>(), F(radii));
        p.part = left;
        p.right_part = right;
        p.lateral = Eigen::Vector3f::UnitY();  // in the ellipsoid's own axes
        p.color_slot = slot;
        st.parts.push_back(p);
    };
    ellipsoid(o + R_spine * Vector3d(0, 0, 0.70 * d.spine), R_spine, d.chest_radii,
              BodyPart::kChestLeft, BodyPart::kChestRight, 2);
    ellipsoid(o + R_spine * Vector3d(0, 0, 0.18 * d.spine), R_pelvis, d.abdomen_radii,
              BodyPart::kHipLeft, BodyPart::kHipRight, 3);
    ellipsoid(head_c, R_head, d.head_radii, BodyPart::kHeadLeft, BodyPart::kHeadRight, 0);
    capsule(neck_base - 0.02 * d.s * up, head_c - 0.05 * d.s * R_head.col(2), d.r_neck,
            BodyPart::kNeck, BodyPart::kNone, 0, 0);

    // Lowest surface point, for ground contact.
    double lowest = 1e9;
    for (const BodyShapePart& p : st.parts) {
        const Shape& s = p.shape;
        if (s.kind == ShapeKind::kCapsule) {
            lowest = std::min<double>(lowest, std::min(s.a.z(), s.b.z()) - s.size.x());
        } else {
            // Lowest point of an ellipsoid: centre z - |R^T e_z| weighted by radii.
            const Eigen::Vector3f ez = s.rotation.transpose() * Eigen::Vector3f::UnitZ();
            lowest = std::min<double>(lowest, s.a.z() - ez.cwiseProduct(s.size).norm());
        }
    }
    st.lowest_z = lowest;
    if (ground_contact) {
        const Eigen::Vector3f shift(0, 0, static_cast<float>(-lowest));
        for (BodyShapePart& p : st.parts) {
            p.shape.a += shift;
            p.shape.b += shift;
        }
        for (Joint3D& jt : j.joints) jt.position.z() -= lowest;
        st.head_top.z() -= lowest;
        st.lowest_z = 0;
    }
    return st;
}

}  // namespace percept::sim
