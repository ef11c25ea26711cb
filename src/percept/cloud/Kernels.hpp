#pragma once
/// The per-pixel kernels shared by the CPU and CUDA paths (plain C++, no library types), so that
/// both compute bit-for-bit the same formulas.
///
/// Unprojection, seed thesis Eq. (2.2): X = (x - cx) d / fx, Y = (y - cy) d / fy, Z = d. With lens
/// distortion the per-pixel undistorted normalized coordinates (x', y') are precomputed once per
/// camera (the "ray table"), so X = x' d, Y = y' d in both cases.

#include <cmath>
#include <cstdint>

#if defined(__CUDACC__)
#define PERCEPT_HD __host__ __device__
#else
#define PERCEPT_HD
#endif

namespace percept::cloud::kernels {

/// Depth counts to metres with range limits; NaN where there is no valid depth.
PERCEPT_HD inline float DepthMetres(std::uint16_t counts, float unit_m, float min_m, float max_m) {
    const float z = static_cast<float>(counts) * unit_m;
    // Bitwise, not short-circuit, so that the CPU loop stays branch-free and vectorizes.
    const bool ok = (counts != 0) & (z >= min_m) & (z <= max_m);
    return ok ? z : NAN;
}

/// One point of the cloud from its ray (x', y') and depth z (NaN stays NaN).
PERCEPT_HD inline void Unproject(float ray_x, float ray_y, float z, float& X, float& Y, float& Z) {
    X = ray_x * z;
    Y = ray_y * z;
    Z = z;
}

/// Infrared contrast rescaling: v mapped linearly from [lo, lo + range] to [0, 255], clamped, in
/// 16.16 fixed point: out = min(255, (clamp(v - lo, 0, range) * scale_q16) >> 16). Integer
/// arithmetic vectorizes where float-to-byte conversion does not, and the CPU's SIMD path
/// computes exactly this (with 16-bit lanes when scale_q16 < 65536, i.e. range > 255).
struct IrScale {
    int lo = 0;
    int range = 1;      ///< hi - lo, >= 1
    int scale_q16 = 0;  ///< ceil(255 * 65536 / range): v = lo + range maps to 255
};

PERCEPT_HD inline IrScale MakeIrScale(int lo, int hi) {
    IrScale s;
    s.lo = lo;
    s.range = hi > lo ? hi - lo : 1;
    s.scale_q16 = (255 * 65536 + s.range - 1) / s.range;
    return s;
}

PERCEPT_HD inline std::uint8_t RescaleIr(std::uint16_t v, const IrScale& s) {
    int d = static_cast<int>(v) - s.lo;
    d = d < 0 ? 0 : (d > s.range ? s.range : d);
    const long long out = (static_cast<long long>(d) * s.scale_q16) >> 16;
    return static_cast<std::uint8_t>(out > 255 ? 255 : out);
}

}  // namespace percept::cloud::kernels
