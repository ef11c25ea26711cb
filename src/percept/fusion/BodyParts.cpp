#include "percept/fusion/BodyParts.hpp"

#include <array>

namespace percept::fusion {

std::string_view PartName(int label) {
    static constexpr std::array<std::string_view, kNumLabels> kNames = {
        "background", "head_left",    "head_right",    "neck",         "chest_left",
        "chest_right", "hip_left",    "hip_right",     "upper_arm_left", "upper_arm_right",
        "elbow_left", "elbow_right",  "forearm_left",  "forearm_right", "hand_left",
        "hand_right", "thigh_left",   "thigh_right",   "knee_left",    "knee_right",
        "shin_left",  "shin_right",   "foot_left",     "foot_right"};
    return label >= 0 && label < kNumLabels ? kNames[static_cast<std::size_t>(label)] : "?";
}

int MirrorPart(int label) {
    if (label <= 0 || label >= kNumLabels || label == static_cast<int>(Part::kNeck)) return label;
    // Pairs are (odd, even) from head_left = 1, except after the neck (3): (4, 5), (6, 7), ...
    if (label <= 2) return label == 1 ? 2 : 1;
    return label % 2 == 0 ? label + 1 : label - 1;
}

}  // namespace percept::fusion
