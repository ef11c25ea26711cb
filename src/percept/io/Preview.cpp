#include "percept/io/Preview.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace percept::io {

namespace {

// A perceptually ordered rainbow from red (0) through yellow, green and cyan to blue (1).
void Rainbow(double s, std::uint8_t* rgb) {
    s = std::clamp(s, 0.0, 1.0);
    const double h = s * 240.0 / 60.0;  // hue 0 (red) .. 240 (blue), in sextants
    const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
    double r = 0, g = 0, b = 0;
    if (h < 1) r = 1, g = x;
    else if (h < 2) r = x, g = 1;
    else if (h < 3) g = 1, b = x;
    else b = 1, g = 1 - (h - 3);
    rgb[0] = static_cast<std::uint8_t>(255 * r);
    rgb[1] = static_cast<std::uint8_t>(255 * g);
    rgb[2] = static_cast<std::uint8_t>(255 * b);
}

}  // namespace

ColorImage FalseColorDepth(const DepthImage& depth, double unit_m, double min_m, double max_m) {
    ColorImage out(depth.width(), depth.height(), 3);
    for (std::size_t i = 0; i < depth.size(); ++i) {
        if (depth.data()[i] == 0) continue;
        Rainbow((depth.data()[i] * unit_m - min_m) / (max_m - min_m), out.data() + 3 * i);
    }
    return out;
}

ColorImage StretchIr(const IrImage& ir) {
    ColorImage out(ir.width(), ir.height(), 3);
    if (ir.empty()) return out;
    std::vector<std::uint16_t> v(ir.data(), ir.data() + ir.size());
    std::sort(v.begin(), v.end());
    const double lo = v[v.size() / 100], hi = std::max<double>(v[v.size() * 99 / 100], lo + 1);
    for (std::size_t i = 0; i < ir.size(); ++i) {
        const auto g = static_cast<std::uint8_t>(std::clamp((ir.data()[i] - lo) / (hi - lo), 0.0, 1.0) * 255);
        std::fill_n(out.data() + 3 * i, 3, g);
    }
    return out;
}

ColorImage LabelColors(const LabelImage& labels) {
    ColorImage out(labels.width(), labels.height(), 3);
    for (std::size_t i = 0; i < labels.size(); ++i) {
        const unsigned l = labels.data()[i];
        if (l == 0) continue;
        // Golden-ratio hue steps give neighbouring labels distinct colors.
        Rainbow(std::fmod(l * 0.618033988749895, 1.0), out.data() + 3 * i);
        if (l % 2 == 0) {
            for (int c = 0; c < 3; ++c) out.data()[3 * i + c] = static_cast<std::uint8_t>(out.data()[3 * i + c] * 0.6);
        }
    }
    return out;
}

}  // namespace percept::io
