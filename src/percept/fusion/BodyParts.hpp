#pragma once
/// The body-part labels the depth-only skeleton classifies (seed thesis Sec. 3.4.2): 23 parts and
/// the background, numbered as the simulator's label images (sim::BodyPart). Left and right are
/// the person's own.

#include <cstdint>
#include <string_view>

namespace percept::fusion {

enum class Part : std::uint8_t {
    kBackground = 0,
    kHeadLeft, kHeadRight, kNeck, kChestLeft, kChestRight, kHipLeft, kHipRight,
    kUpperArmLeft, kUpperArmRight, kElbowLeft, kElbowRight, kForearmLeft, kForearmRight,
    kHandLeft, kHandRight, kThighLeft, kThighRight, kKneeLeft, kKneeRight, kShinLeft,
    kShinRight, kFootLeft, kFootRight,
};
constexpr int kNumParts = 23;             ///< labels 1..23
constexpr int kNumLabels = kNumParts + 1;  ///< with the background (0)

/// snake_case name ("head_left", "background").
std::string_view PartName(int label);
/// The label of the other side (head_left <-> head_right); the neck and background map to
/// themselves.
int MirrorPart(int label);

}  // namespace percept::fusion
