#pragma once
/// Drawing skeletons over an image (for `percept pose` and previews).

#include "percept/core/Image.hpp"
#include "percept/core/Skeleton.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace percept::pose {

/// Draws each skeleton's bones and joints (valid joints only) in a per-person color, and its
/// index (or "#id" when the skeleton has an id, e.g. a track's) and score beside the head. The
/// image must be RGB.
void DrawSkeletons(ColorImage& rgb, const std::vector<Skeleton2D>& skeletons);

/// The RGB color DrawSkeletons gives the person with this key (its id, else its index), for
/// other pictures of the same people.
std::array<std::uint8_t, 3> PersonColor(std::size_t key);

}  // namespace percept::pose
