#pragma once
/// Depth (+ IR or registered color) to an organized point cloud, on the CPU or with CUDA,
/// behind one interface. Buffers are allocated once per camera size and reused every frame.

#include "percept/core/Image.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/PointCloud.hpp"

#include <memory>
#include <string>

namespace percept::cloud {

enum class Device { kCpu, kCuda };

/// What colors the points get.
enum class CloudColor {
    kNone,
    kIr,   ///< the IR image, contrast-rescaled to 8 bits, in R = G = B (seed thesis Sec. 2.2)
    kRgb,  ///< a color image registered to the depth image (same size)
};

struct CloudConfig {
    Device device = Device::kCpu;
    /// CPU: rows are split over this many threads (0: one per core). The work is bound by memory
    /// bandwidth: on the 2-core benchmark machine one thread is fastest (bench/README.md).
    int threads = 1;
    double depth_unit_m = 0.001;  ///< metres per depth count
    double min_range_m = 0.3;     ///< nearer depth is invalid
    double max_range_m = 10.0;    ///< farther depth is invalid
    CloudColor color = CloudColor::kNone;
    /// IR rescaling: the percentiles mapped to 0 and 255 (recomputed per frame).
    double ir_low_percentile = 1.0, ir_high_percentile = 99.0;
};

/// True when this build has the CUDA path and a CUDA device is present.
bool CudaAvailable();
/// "built without CUDA", "no CUDA device", or the device's name.
std::string CudaStatus();

class CloudGenerator {
public:
    /// Throws percept::Error for invalid settings, or for Device::kCuda when CudaAvailable()
    /// is false (saying "built without CUDA" or "no CUDA device").
    CloudGenerator(const Intrinsics& depth_intrinsics, const CloudConfig& config = {});
    ~CloudGenerator();
    CloudGenerator(CloudGenerator&&) noexcept;
    CloudGenerator& operator=(CloudGenerator&&) noexcept;

    /// Fills `out` (organized, the depth image's size; invalid points NaN). `ir` is needed for
    /// CloudColor::kIr and `color` for kRgb. Throws percept::Error when an image's size does not
    /// match the intrinsics (this is a setup error, not a per-frame condition).
    void Process(const DepthImage& depth, const IrImage* ir, const ColorImage* color, PointCloud& out);

    const Intrinsics& intrinsics() const { return intrinsics_; }
    const CloudConfig& config() const { return config_; }

    struct Impl;

private:
    Intrinsics intrinsics_;
    CloudConfig config_;
    std::unique_ptr<Impl> impl_;
};

namespace kernels {
struct IrScale;
}

/// One row of IR values rescaled into R = G = B bytes (3 per pixel); SIMD where the CPU has it
/// and `allow_simd` (exposed so that tests can check that both paths agree).
void IrToRgbRow(const std::uint16_t* ir, int n, const kernels::IrScale& scale, std::uint8_t* rgb, bool allow_simd);

/// The IR levels [lo, hi] at the given percentiles of the non-zero pixels.
void IrPercentiles(const IrImage& ir, double low_percentile, double high_percentile, float& lo, float& hi);

}  // namespace percept::cloud
