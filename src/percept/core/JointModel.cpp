#include "percept/core/JointModel.hpp"

namespace percept {
namespace {

constexpr std::array<std::string_view, kNumJoints> kNames = {
    "nose",       "left_eye",    "right_eye",      "left_ear",       "right_ear",
    "left_shoulder", "right_shoulder", "left_elbow", "right_elbow", "left_wrist",
    "right_wrist", "left_hip",   "right_hip",      "left_knee",      "right_knee",
    "left_ankle", "right_ankle", "chest"};

}  // namespace

std::string_view JointName(Joint joint) {
    const int i = Index(joint);
    return (i >= 0 && i < kNumJoints) ? kNames[i] : std::string_view("invalid");
}

std::optional<Joint> JointFromName(std::string_view name) {
    for (int i = 0; i < kNumJoints; ++i) {
        if (kNames[i] == name) return static_cast<Joint>(i);
    }
    return std::nullopt;
}

Joint Mirror(Joint joint) {
    const int i = Index(joint);
    // Left/right pairs are adjacent: odd = left, even = right, from 1 (eyes) to 16 (ankles).
    if (i >= 1 && i <= 16) return static_cast<Joint>(i % 2 == 1 ? i + 1 : i - 1);
    return joint;
}

const std::array<std::pair<Joint, Joint>, 17>& Bones() {
    using J = Joint;
    static const std::array<std::pair<Joint, Joint>, 17> bones = {{
        {J::kChest, J::kNose},
        {J::kNose, J::kLeftEye},
        {J::kNose, J::kRightEye},
        {J::kLeftEye, J::kLeftEar},
        {J::kRightEye, J::kRightEar},
        {J::kChest, J::kLeftShoulder},
        {J::kChest, J::kRightShoulder},
        {J::kLeftShoulder, J::kLeftElbow},
        {J::kRightShoulder, J::kRightElbow},
        {J::kLeftElbow, J::kLeftWrist},
        {J::kRightElbow, J::kRightWrist},
        {J::kChest, J::kLeftHip},
        {J::kChest, J::kRightHip},
        {J::kLeftHip, J::kLeftKnee},
        {J::kRightHip, J::kRightKnee},
        {J::kLeftKnee, J::kLeftAnkle},
        {J::kRightKnee, J::kRightAnkle},
    }};
    return bones;
}

}  // namespace percept
