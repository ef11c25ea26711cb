#pragma once
/// Depth image cleaning before unprojection: range limits, flying-pixel removal at depth edges
/// (the time-of-flight artefact where a pixel mixes foreground and background), and an
/// edge-aware (bilateral) smoothing that averages only neighbours at a similar depth.

#include "percept/core/Image.hpp"

#include <cstddef>
#include <vector>

namespace percept::cloud {

struct DepthFilterConfig {
    double depth_unit_m = 0.001;
    double min_range_m = 0.3, max_range_m = 10.0;  ///< outside: set to 0 (no depth)
    /// A pixel whose depth lies between its two neighbours along a row, column or diagonal and
    /// differs from both by more than jump_m + jump_rel * z is a flying pixel, set to 0.
    bool remove_flying_pixels = true;
    double flying_jump_m = 0.02, flying_jump_rel = 0.02;
    /// Bilateral smoothing: window radius, spatial sigma (pixels), depth sigma relative to depth
    /// (sigma_d = smooth_sigma_m + smooth_sigma_rel * z); neighbours beyond 3 sigma_d are ignored,
    /// so depth edges stay sharp.
    bool smooth = true;
    int radius_px = 2;
    double sigma_space_px = 1.5;
    double smooth_sigma_m = 0.002, smooth_sigma_rel = 0.004;
};

/// What a pass changed.
struct DepthFilterStats {
    std::size_t out_of_range = 0;
    std::size_t flying_removed = 0;
};

class DepthFilter {
public:
    /// Throws percept::Error for invalid settings.
    explicit DepthFilter(const DepthFilterConfig& config = {});
    /// Filters `in` into `out` (resized; reused buffers, no allocation after the first frame).
    DepthFilterStats Apply(const DepthImage& in, DepthImage& out);
    const DepthFilterConfig& config() const { return config_; }

private:
    DepthFilterConfig config_;
    DepthImage work_;
    std::vector<float> spatial_;   // (2r+1)^2 spatial weights
    std::vector<float> range_lut_; // exp(-u/2) for u = (dz/sigma)^2 in [0, 9), 256 steps
};

/// Infrared contrast rescaling into 8 bits: the low and high percentiles of the non-zero pixels
/// map to 0 and 255 (a robust stretch: a few saturated or dead pixels do not set the scale).
void RescaleIr(const IrImage& ir, double low_percentile, double high_percentile, Image<std::uint8_t>& out);

}  // namespace percept::cloud
