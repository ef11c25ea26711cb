#include "percept/core/Depth.hpp"

#include <cmath>
#include <limits>

namespace percept {

void DepthToMetres(ImageView<const std::uint16_t> depth, double unit_m, DepthImageF& out) {
    PERCEPT_ENSURE(std::isfinite(unit_m) && unit_m > 0, "depth unit must be > 0, got {}", unit_m);
    PERCEPT_ENSURE(depth.channels() == 1, "depth must have one channel, got {}", depth.channels());
    out.Resize(depth.width(), depth.height());
    const float unit = static_cast<float>(unit_m);
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    for (int y = 0; y < depth.height(); ++y) {
        const std::uint16_t* in = depth.Row(y);
        float* o = out.Row(y);
        for (int x = 0; x < depth.width(); ++x) o[x] = in[x] == 0 ? nan : in[x] * unit;
    }
}

DepthConversionStats MetresToDepth(ImageView<const float> metres, double unit_m, DepthImage& out) {
    PERCEPT_ENSURE(std::isfinite(unit_m) && unit_m > 0, "depth unit must be > 0, got {}", unit_m);
    PERCEPT_ENSURE(metres.channels() == 1, "depth must have one channel, got {}",
                   metres.channels());
    out.Resize(metres.width(), metres.height());
    DepthConversionStats stats;
    const double inv = 1.0 / unit_m;
    for (int y = 0; y < metres.height(); ++y) {
        const float* in = metres.Row(y);
        std::uint16_t* o = out.Row(y);
        for (int x = 0; x < metres.width(); ++x) {
            const float m = in[x];
            if (!std::isfinite(m) || m <= 0.0f) {
                o[x] = 0;
                ++stats.invalid;
                continue;
            }
            const double counts = std::round(m * inv);
            if (counts > 65535.0) {
                o[x] = 0;
                ++stats.out_of_range;
            } else {
                // A positive depth that rounds to 0 counts would read as "no measurement".
                o[x] = static_cast<std::uint16_t>(std::max(counts, 1.0));
            }
        }
    }
    return stats;
}

}  // namespace percept
