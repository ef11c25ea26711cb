#include "percept/net/Messages.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace percept::net {

std::string CalibrationFingerprint(const std::vector<CameraInfo>& cameras) {
    std::vector<std::string> parts;
    // Values on fixed grids (rotations 1e-9, translations a micrometre, intrinsics 1e-6), so
    // that a file written and read again (a quaternion to a matrix and back) gives the same text.
    auto q = [](double v, double step) { return std::llround(v / step); };
    auto pose = [&](const Isometry3d& T) {
        std::string out;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) out += fmt::format("{} ", q(T.matrix()(r, c), c < 3 ? 1e-9 : 1e-6));
        return out;
    };
    auto intr = [&](const std::optional<Intrinsics>& k) {
        if (!k) return std::string("-");
        std::string out = fmt::format("{}x{} {} {} {} {}", k->width(), k->height(), q(k->fx(), 1e-6), q(k->fy(), 1e-6),
                                      q(k->cx(), 1e-6), q(k->cy(), 1e-6));
        for (const double d : k->distortion()) out += fmt::format(" {}", q(d, 1e-9));
        return out;
    };
    for (const CameraInfo& c : cameras) {
        parts.push_back(fmt::format("{}|{}|{}|{}|{}|{}|{}", c.id, intr(c.depth), intr(c.color), pose(c.T_cam_color),
                                    static_cast<int>(c.mount), pose(c.T_world_cam), q(c.depth_unit_m, 1e-9)));
    }
    std::sort(parts.begin(), parts.end());
    // 64-bit FNV-1a over the canonical text.
    std::uint64_t h = 1469598103934665603ull;
    for (const auto& p : parts) {
        for (const char ch : p + "\n") {
            h ^= static_cast<unsigned char>(ch);
            h *= 1099511628211ull;
        }
    }
    return fmt::format("{:016x}", h);
}

}  // namespace percept::net
