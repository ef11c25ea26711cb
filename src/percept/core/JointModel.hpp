#pragma once
/// The joint model: COCO-17 keypoints (in COCO's order) plus a derived chest centroid.
///
/// The chest (index 17) is the midpoint of the two shoulders, like OpenPose's "neck"; it is the
/// skeleton centroid the master uses for data association (seed thesis, Sec. 4.2.3).

#include <array>
#include <optional>
#include <string_view>
#include <utility>

namespace percept {

enum class Joint : int {
    kNose = 0,
    kLeftEye,
    kRightEye,
    kLeftEar,
    kRightEar,
    kLeftShoulder,
    kRightShoulder,
    kLeftElbow,
    kRightElbow,
    kLeftWrist,
    kRightWrist,
    kLeftHip,
    kRightHip,
    kLeftKnee,
    kRightKnee,
    kLeftAnkle,
    kRightAnkle,
    kChest,  ///< derived: midpoint of the shoulders
};

constexpr int kNumCocoJoints = 17;  ///< joints a COCO-17 estimator outputs
constexpr int kNumJoints = 18;      ///< kNumCocoJoints + the derived chest

constexpr int Index(Joint j) { return static_cast<int>(j); }

/// COCO's per-keypoint OKS constants σ (cocoeval.py), COCO-17 order: OKS uses k = 2σ.
inline constexpr std::array<double, kNumCocoJoints> kCocoKeypointSigma = {
    0.026, 0.025, 0.025, 0.035, 0.035, 0.079, 0.079, 0.072, 0.072, 0.062, 0.062, 0.107, 0.107, 0.087, 0.087, 0.089, 0.089};
/// snake_case name ("left_shoulder", "chest").
std::string_view JointName(Joint joint);
/// The joint with this name, if any.
std::optional<Joint> JointFromName(std::string_view name);
/// The left/right counterpart (left_eye <-> right_eye); centre joints map to themselves.
Joint Mirror(Joint joint);

/// The bones drawn for a skeleton and used as its kinematic tree (parent, child), 17 of them;
/// the chest is the root.
const std::array<std::pair<Joint, Joint>, 17>& Bones();

}  // namespace percept
