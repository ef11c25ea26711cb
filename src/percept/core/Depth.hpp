#pragma once
/// Conversions between depth in sensor counts (uint16, 0 = no measurement) and in metres
/// (float, NaN = no measurement). Invalid input never becomes a plausible-looking depth: NaN,
/// infinite, zero or negative metres and values beyond the 16-bit range become "no measurement"
/// and are counted.

#include "percept/core/Image.hpp"

#include <cstddef>

namespace percept {

/// What a conversion to counts rejected.
struct DepthConversionStats {
    std::size_t invalid = 0;       ///< NaN, infinite, zero or negative
    std::size_t out_of_range = 0;  ///< too far for 16 bits at this unit
};

/// out(x, y) = depth(x, y) * unit_m, or NaN where depth is 0. Resizes `out` (keeps its buffer).
/// Precondition: unit_m > 0 and finite.
void DepthToMetres(ImageView<const std::uint16_t> depth, double unit_m, DepthImageF& out);

/// out(x, y) = round(metres(x, y) / unit_m), or 0 where the input is not a valid depth.
/// Resizes `out`. Precondition: unit_m > 0 and finite.
DepthConversionStats MetresToDepth(ImageView<const float> metres, double unit_m, DepthImage& out);

}  // namespace percept
