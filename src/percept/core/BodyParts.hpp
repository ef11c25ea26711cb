#pragma once
/// The body-part labels of percept's body model: the simulator renders them into its label
/// images, the depth-only skeleton's forest learns and predicts them. Left and right are the
/// person's own.

#include <cstdint>
#include <string_view>

namespace percept {

enum class BodyPart : std::uint8_t {
    kNone = 0,  ///< not a person (the background)
    kHeadLeft, kHeadRight, kNeck, kChestLeft, kChestRight, kHipLeft, kHipRight,
    kUpperArmLeft, kUpperArmRight, kElbowLeft, kElbowRight, kForearmLeft, kForearmRight,
    kHandLeft, kHandRight, kThighLeft, kThighRight, kKneeLeft, kKneeRight, kShinLeft,
    kShinRight, kFootLeft, kFootRight,
};
constexpr int kNumBodyParts = 23;  ///< labels 1..23

/// snake_case name ("head_left"; "none" for kNone, "invalid" out of range).
std::string_view BodyPartName(BodyPart part);
/// The part of the other side (head_left <-> head_right); the neck and kNone map to themselves.
BodyPart MirrorBodyPart(BodyPart part);

}  // namespace percept
