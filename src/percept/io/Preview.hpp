#pragma once
/// Pictures for people: depth in false color, infrared contrast-stretched, labels in a palette.

#include "percept/core/Image.hpp"

namespace percept::io {

/// Depth (counts of `unit_m` metres) in false color from near (red) to far (blue) over
/// [min_m, max_m]; missing depth is black.
ColorImage FalseColorDepth(const DepthImage& depth, double unit_m, double min_m, double max_m);
/// Infrared mapped to 8-bit gray between its 1st and 99th percentiles.
ColorImage StretchIr(const IrImage& ir);
/// Labels in a fixed palette of distinct colors; 0 is black.
ColorImage LabelColors(const LabelImage& labels);

}  // namespace percept::io
