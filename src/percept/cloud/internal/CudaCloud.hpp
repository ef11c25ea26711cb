#pragma once
// The CUDA path of CloudGenerator (internal to cloud). Implemented in CudaCloud.cu when the
// build has CUDA; plain types only, so that no CUDA header reaches the C++ files.

#include <cstdint>
#include <memory>
#include <string>

namespace percept::cloud::internal {

/// Device buffers for one camera size, allocated once; pinned host staging buffers; streams.
class CudaCloud {
public:
    /// Allocates everything for width x height; uploads the ray table (2 floats per pixel,
    /// x' then y', pixel-interleaved). Throws percept::Error on CUDA errors.
    CudaCloud(int width, int height, const float* rays);
    ~CudaCloud();
    CudaCloud(const CudaCloud&) = delete;
    CudaCloud& operator=(const CudaCloud&) = delete;

    /// One frame: upload depth (and ir or rgb), unproject, download x, y, z (and rgb).
    /// color_mode: 0 none, 1 IR rescaled (kernels::IrScale fields), 2 registered RGB.
    void Process(const std::uint16_t* depth, const std::uint16_t* ir, const std::uint8_t* rgb,
                 float unit_m, float min_m, float max_m, int color_mode, int ir_lo, int ir_range,
                 int ir_scale_q16, float* x, float* y, float* z, std::uint8_t* rgb_out);

private:
    struct State;
    std::unique_ptr<State> s_;
};

/// Number of CUDA devices (0 when none, or when the driver is missing).
int CudaDeviceCount();
std::string CudaDeviceName();

}  // namespace percept::cloud::internal
