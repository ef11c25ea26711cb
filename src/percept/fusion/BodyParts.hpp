#pragma once
/// The body-part labels the depth-only skeleton classifies (seed thesis Sec. 3.4.2): percept's
/// 23 parts (core/BodyParts.hpp, the simulator's label images) and the background, 0.

#include "percept/core/BodyParts.hpp"

#include <string_view>

namespace percept::fusion {

using Part = percept::BodyPart;
constexpr int kNumParts = kNumBodyParts;   ///< labels 1..23
constexpr int kNumLabels = kNumParts + 1;  ///< with the background (0)

/// snake_case name ("head_left", "background" for 0).
std::string_view PartName(int label);
/// The label of the other side (head_left <-> head_right); the neck and background map to
/// themselves.
inline int MirrorPart(int label) {
    return label > 0 && label < kNumLabels ? static_cast<int>(MirrorBodyPart(static_cast<Part>(label))) : label;
}

}  // namespace percept::fusion
