#pragma once
/// Drawing skeletons over an image (for `percept pose` and previews).

#include "percept/core/Image.hpp"
#include "percept/core/Skeleton.hpp"

#include <vector>

namespace percept::pose {

/// Draws each skeleton's bones and joints (valid joints only) in a per-person color, and its
/// index (or "#id" when the skeleton has an id, e.g. a track's) and score beside the head. The
/// image must be RGB.
void DrawSkeletons(ColorImage& rgb, const std::vector<Skeleton2D>& skeletons);

}  // namespace percept::pose
