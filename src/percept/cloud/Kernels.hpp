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
    return (counts != 0 && z >= min_m && z <= max_m) ? z : NAN;
}

/// One point of the cloud from its ray (x', y') and depth z (NaN stays NaN).
PERCEPT_HD inline void Unproject(float ray_x, float ray_y, float z, float& X, float& Y, float& Z) {
    X = ray_x * z;
    Y = ray_y * z;
    Z = z;
}

/// Infrared contrast rescaling: v mapped linearly from [lo, hi] to [0, 255], clamped.
/// `scale` is 255 / (hi - lo).
PERCEPT_HD inline std::uint8_t RescaleIr(std::uint16_t v, float lo, float scale) {
    float s = (static_cast<float>(v) - lo) * scale;
    s = s < 0.0f ? 0.0f : (s > 255.0f ? 255.0f : s);
    return static_cast<std::uint8_t>(s + 0.5f);
}

}  // namespace percept::cloud::kernels
