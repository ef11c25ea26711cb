#include "percept/cloud/DepthFilter.hpp"

#include "percept/cloud/CloudGenerator.hpp"
#include "percept/cloud/Kernels.hpp"
#include "percept/core/Error.hpp"

#include <cmath>

namespace percept::cloud {

DepthFilter::DepthFilter(const DepthFilterConfig& c) : config_(c) {
    PERCEPT_ENSURE(c.depth_unit_m > 0, "depth_unit_m must be > 0");
    PERCEPT_ENSURE(c.min_range_m >= 0 && c.max_range_m > c.min_range_m, "need 0 <= min_range_m < max_range_m");
    PERCEPT_ENSURE(c.radius_px >= 1 && c.radius_px <= 7, "radius_px must be in 1..7, got {}", c.radius_px);
    PERCEPT_ENSURE(c.sigma_space_px > 0 && c.smooth_sigma_m > 0 && c.smooth_sigma_rel >= 0,
                   "smoothing sigmas must be positive");
    PERCEPT_ENSURE(c.flying_jump_m > 0 && c.flying_jump_rel >= 0, "flying-pixel thresholds must be positive");
    const int r = c.radius_px;
    for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
            spatial_.push_back(static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2 * c.sigma_space_px * c.sigma_space_px))));
        }
    }
    for (int i = 0; i < 256; ++i) range_lut_.push_back(static_cast<float>(std::exp(-0.5 * 9.0 * i / 256.0)));
}

DepthFilterStats DepthFilter::Apply(const DepthImage& in, DepthImage& out) {
    PERCEPT_ENSURE(in.channels() == 1, "depth must have one channel");
    const DepthFilterConfig& c = config_;
    const int w = in.width(), h = in.height();
    DepthFilterStats stats;
    const auto lo = static_cast<std::uint16_t>(std::min(65535.0, std::ceil(c.min_range_m / c.depth_unit_m)));
    const auto hi = static_cast<std::uint16_t>(std::min(65535.0, std::floor(c.max_range_m / c.depth_unit_m)));
    DepthImage& clean = c.smooth ? work_ : out;
    clean.Resize(w, h);
    for (std::size_t i = 0; i < in.size(); ++i) {
        const std::uint16_t v = in.data()[i];
        const bool ok = v >= lo && v <= hi;
        if (v != 0 && !ok) ++stats.out_of_range;
        clean.data()[i] = ok ? v : 0;
    }
    if (c.remove_flying_pixels) {
        // Decide on the range-limited image, clear afterwards, so that removals do not cascade.
        std::vector<std::size_t> flying;
        const double jump0 = c.flying_jump_m / c.depth_unit_m;
        const int axes[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
        for (int y = 1; y + 1 < h; ++y) {
            for (int x = 1; x + 1 < w; ++x) {
                const double z = clean(x, y);
                if (z == 0) continue;
                const double t = jump0 + c.flying_jump_rel * z;
                for (const auto& a : axes) {
                    const double p = clean(x - a[0], y - a[1]), q = clean(x + a[0], y + a[1]);
                    if (p == 0 || q == 0) continue;
                    if ((z - p) * (z - q) < 0 && std::abs(z - p) > t && std::abs(z - q) > t) {
                        flying.push_back(static_cast<std::size_t>(y) * w + x);
                        break;
                    }
                }
            }
        }
        for (std::size_t i : flying) clean.data()[i] = 0;
        stats.flying_removed = flying.size();
    }
    if (!c.smooth) return stats;
    out.Resize(w, h);
    const int r = c.radius_px;
    const float s0 = static_cast<float>(c.smooth_sigma_m / c.depth_unit_m);
    const float s1 = static_cast<float>(c.smooth_sigma_rel);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const float z = clean(x, y);
            if (z == 0) {
                out(x, y) = 0;
                continue;
            }
            const float sigma = s0 + s1 * z;
            const float inv = 1.0f / (sigma * sigma);
            float sum = 0, wsum = 0;
            const int y0 = std::max(0, y - r), y1 = std::min(h - 1, y + r);
            const int x0 = std::max(0, x - r), x1 = std::min(w - 1, x + r);
            for (int yy = y0; yy <= y1; ++yy) {
                const std::uint16_t* row = clean.Row(yy);
                const float* sw = &spatial_[static_cast<std::size_t>(yy - y + r) * (2 * r + 1) + (x0 - x + r)];
                for (int xx = x0; xx <= x1; ++xx, ++sw) {
                    const float v = row[xx];
                    if (v == 0) continue;
                    const float dz = v - z;
                    const float u = dz * dz * inv;  // (dz / sigma)^2
                    if (u >= 9.0f) continue;        // beyond 3 sigma: another surface
                    const float wgt = *sw * range_lut_[static_cast<int>(u * (256.0f / 9.0f))];
                    sum += wgt * v;
                    wsum += wgt;
                }
            }
            out(x, y) = static_cast<std::uint16_t>(std::lround(sum / wsum));
        }
    }
    return stats;
}

void RescaleIr(const IrImage& ir, double low, double high, Image<std::uint8_t>& out) {
    PERCEPT_ENSURE(low >= 0 && low < high && high <= 100, "IR percentiles must satisfy 0 <= low < high <= 100");
    float lo = 0, hi = 1;
    IrPercentiles(ir, low, high, lo, hi);
    const kernels::IrScale scale = kernels::MakeIrScale(static_cast<int>(lo), static_cast<int>(hi));
    out.Resize(ir.width(), ir.height());
    for (std::size_t i = 0; i < ir.size(); ++i) out.data()[i] = kernels::RescaleIr(ir.data()[i], scale);
}

}  // namespace percept::cloud
