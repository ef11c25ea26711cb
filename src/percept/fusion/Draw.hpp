#pragma once
/// Pictures of a depth-only skeleton: the (virtual) depth image, the forest's part labels, and
/// the joints and bones over the labels, side by side and cropped to the person.

#include "percept/core/Image.hpp"
#include "percept/fusion/DepthSkeleton.hpp"

#include <array>
#include <cstdint>

namespace percept::fusion {

/// The RGB color of a part label in the pictures (background black).
std::array<std::uint8_t, 3> PartColor(int label);

/// Three panels (depth, labels, joints) of `result`'s image, each cropped to the person with a
/// margin and scaled to `panel_height` pixels. An empty result gives a small black image.
ColorImage DrawDepthSkeleton(const DepthSkeletonResult& result, int panel_height = 320);

}  // namespace percept::fusion
