#include "percept/core/BodyParts.hpp"

#include <array>

namespace percept {

std::string_view BodyPartName(BodyPart part) {
    static constexpr std::array<std::string_view, kNumBodyParts + 1> kNames = {
        "none",        "head_left",     "head_right",   "neck",           "chest_left",
        "chest_right", "hip_left",      "hip_right",    "upper_arm_left", "upper_arm_right",
        "elbow_left",  "elbow_right",   "forearm_left", "forearm_right",  "hand_left",
        "hand_right",  "thigh_left",    "thigh_right",  "knee_left",      "knee_right",
        "shin_left",   "shin_right",    "foot_left",    "foot_right"};
    const auto i = static_cast<std::size_t>(part);
    return i < kNames.size() ? kNames[i] : std::string_view("invalid");
}

BodyPart MirrorBodyPart(BodyPart part) {
    const int l = static_cast<int>(part);
    if (l <= 0 || l > kNumBodyParts || part == BodyPart::kNeck) return part;
    // Pairs: (1, 2) before the neck (3), then (4, 5), (6, 7), ... (22, 23).
    if (l <= 2) return static_cast<BodyPart>(l == 1 ? 2 : 1);
    return static_cast<BodyPart>(l % 2 == 0 ? l + 1 : l - 1);
}

}  // namespace percept
