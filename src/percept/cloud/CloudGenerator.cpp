#include "percept/cloud/CloudGenerator.hpp"

#include "percept/cloud/Kernels.hpp"
#include "percept/cloud/internal/CudaCloud.hpp"
#include "percept/core/Error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif
#include <thread>
#include <vector>

namespace percept::cloud {

struct CloudGenerator::Impl {
    std::vector<float> ray_x, ray_y;  // per pixel, undistorted normalized coordinates
    bool pinhole = true;              // no distortion: x' = (x - cx) / fx, y' = (y - cy) / fy
    std::vector<float> col_x;         // pinhole: x' per column
    std::vector<float> row_y;         // pinhole: y' per row
#if PERCEPT_WITH_CUDA
    std::unique_ptr<internal::CudaCloud> cuda;
#endif
};

bool CudaAvailable() {
#if PERCEPT_WITH_CUDA
    return internal::CudaDeviceCount() > 0;
#else
    return false;
#endif
}

std::string CudaStatus() {
#if PERCEPT_WITH_CUDA
    return internal::CudaDeviceCount() > 0 ? internal::CudaDeviceName() : "no CUDA device";
#else
    return "built without CUDA";
#endif
}

namespace {

// Percentiles from a full 16-bit histogram of every `stride`-th pixel; a stride of 16 still
// samples 13,500 pixels of a Kinect v2 frame, ample for the 1st and 99th percentiles. (Coarser bins are slower: IR values cluster, and
// repeated increments of one bin wait on each other.)
void Percentiles(const IrImage& ir, double low, double high, std::size_t stride, float& lo, float& hi) {
    thread_local std::vector<std::uint32_t> hist;
    hist.assign(65536, 0);
    std::size_t n = 0;
    for (std::size_t i = 0; i < ir.size(); i += stride) {
        const std::uint16_t v = ir.data()[i];
        if (v == 0) continue;
        ++hist[v];
        ++n;
    }
    lo = 0.0f;
    hi = 65535.0f;
    if (n == 0) return;
    const double want_lo = low / 100.0 * n, want_hi = high / 100.0 * n;
    double acc = 0;
    bool have_lo = false;
    for (int v = 0; v < 65536; ++v) {
        acc += hist[v];
        if (!have_lo && acc >= want_lo) {
            lo = static_cast<float>(v);
            have_lo = true;
        }
        if (acc >= want_hi) {
            hi = static_cast<float>(v);
            break;
        }
    }
    if (hi <= lo) hi = lo + 1.0f;
}

// One row of a pinhole camera: rays from the column table and the row's constant. Plain
// restrict pointers, so that the compiler vectorizes it.
void PinholeRow(const std::uint16_t* __restrict d, const float* __restrict col_x, float ray_y, int w,
                float unit, float min_m, float max_m, float* __restrict X, float* __restrict Y,
                float* __restrict Z) {
    for (int x = 0; x < w; ++x) {
        const float z = kernels::DepthMetres(d[x], unit, min_m, max_m);
        kernels::Unproject(col_x[x], ray_y, z, X[x], Y[x], Z[x]);
    }
}

void TableRows(const std::uint16_t* __restrict d, const float* __restrict rx, const float* __restrict ry,
               std::size_t n, float unit, float min_m, float max_m, float* __restrict X,
               float* __restrict Y, float* __restrict Z) {
    for (std::size_t i = 0; i < n; ++i) {
        const float z = kernels::DepthMetres(d[i], unit, min_m, max_m);
        kernels::Unproject(rx[i], ry[i], z, X[i], Y[i], Z[i]);
    }
}

// R = G = B from a row of IR values, scalar.
void IrToRgbScalar(const std::uint16_t* ir, int n, const kernels::IrScale& sc, std::uint8_t* rgb) {
    for (int x = 0; x < n; ++x) {
        const std::uint8_t g = kernels::RescaleIr(ir[x], sc);
        rgb[3 * x] = g;
        rgb[3 * x + 1] = g;
        rgb[3 * x + 2] = g;
    }
}

#if defined(__x86_64__) || defined(__i386__)
// The same with SSSE3: 16 pixels at a time, rescaled in 16-bit lanes (exact while
// scale_q16 < 65536) and spread into 48 interleaved bytes with three byte shuffles.
__attribute__((target("ssse3"))) void IrToRgbSsse3(const std::uint16_t* ir, int n, const kernels::IrScale& sc,
                                                  std::uint8_t* rgb) {
    const __m128i lo = _mm_set1_epi16(static_cast<short>(sc.lo));
    const __m128i range = _mm_set1_epi16(static_cast<short>(sc.range));
    const __m128i scale = _mm_set1_epi16(static_cast<short>(sc.scale_q16));
    const __m128i m0 = _mm_setr_epi8(0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4, 5);
    const __m128i m1 = _mm_setr_epi8(5, 5, 6, 6, 6, 7, 7, 7, 8, 8, 8, 9, 9, 9, 10, 10);
    const __m128i m2 = _mm_setr_epi8(10, 11, 11, 11, 12, 12, 12, 13, 13, 13, 14, 14, 14, 15, 15, 15);
    const __m128i max8 = _mm_set1_epi16(255);
    int x = 0;
    for (; x + 16 <= n; x += 16) {
        __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(ir + x));
        __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(ir + x + 8));
        a = _mm_subs_epu16(a, lo);                    // max(v - lo, 0)
        b = _mm_subs_epu16(b, lo);
        a = _mm_sub_epi16(a, _mm_subs_epu16(a, range));  // min(d, range), unsigned
        b = _mm_sub_epi16(b, _mm_subs_epu16(b, range));
        a = _mm_mulhi_epu16(a, scale);                // (d * scale) >> 16
        b = _mm_mulhi_epu16(b, scale);
        a = _mm_min_epi16(a, max8);
        b = _mm_min_epi16(b, max8);
        const __m128i g = _mm_packus_epi16(a, b);     // 16 gray bytes
        _mm_storeu_si128(reinterpret_cast<__m128i*>(rgb + 3 * x), _mm_shuffle_epi8(g, m0));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(rgb + 3 * x + 16), _mm_shuffle_epi8(g, m1));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(rgb + 3 * x + 32), _mm_shuffle_epi8(g, m2));
    }
    IrToRgbScalar(ir + x, n - x, sc, rgb + 3 * x);
}
#endif

}  // namespace

void IrToRgbRow(const std::uint16_t* ir, int n, const kernels::IrScale& sc, std::uint8_t* rgb, bool allow_simd) {
#if defined(__x86_64__) || defined(__i386__)
    static const bool ssse3 = __builtin_cpu_supports("ssse3");
    if (allow_simd && ssse3 && sc.scale_q16 < 65536 && sc.lo >= 0 && sc.lo <= 65535 && sc.range <= 65535) {
        IrToRgbSsse3(ir, n, sc, rgb);
        return;
    }
#endif
    (void)allow_simd;
    IrToRgbScalar(ir, n, sc, rgb);
}

namespace {

}  // namespace

void IrPercentiles(const IrImage& ir, double low, double high, float& lo, float& hi) {
    Percentiles(ir, low, high, 1, lo, hi);
}



CloudGenerator::CloudGenerator(const Intrinsics& k, const CloudConfig& config)
    : intrinsics_(k), config_(config), impl_(std::make_unique<Impl>()) {
    PERCEPT_ENSURE(!k.empty(), "the depth intrinsics are not set");
    PERCEPT_ENSURE(config.depth_unit_m > 0 && std::isfinite(config.depth_unit_m),
                   "depth_unit_m must be > 0, got {}", config.depth_unit_m);
    PERCEPT_ENSURE(config.min_range_m >= 0 && config.max_range_m > config.min_range_m,
                   "need 0 <= min_range_m < max_range_m, got {} and {}", config.min_range_m,
                   config.max_range_m);
    PERCEPT_ENSURE(config.threads >= 0, "threads must be >= 0, got {}", config.threads);
    PERCEPT_ENSURE(config.ir_low_percentile >= 0 && config.ir_low_percentile < config.ir_high_percentile &&
                       config.ir_high_percentile <= 100,
                   "IR percentiles must satisfy 0 <= low < high <= 100");
    const std::size_t n = static_cast<std::size_t>(k.width()) * k.height();
    impl_->pinhole = !k.HasDistortion();
    for (int x = 0; x < k.width(); ++x) impl_->col_x.push_back(static_cast<float>((x - k.cx()) / k.fx()));
    for (int y = 0; y < k.height(); ++y) impl_->row_y.push_back(static_cast<float>((y - k.cy()) / k.fy()));
    // The per-pixel ray table: for distorted lenses, and for the CUDA kernel.
    if (!impl_->pinhole || config.device == Device::kCuda) {
        impl_->ray_x.resize(n);
        impl_->ray_y.resize(n);
        for (int y = 0; y < k.height(); ++y) {
            for (int x = 0; x < k.width(); ++x) {
                const Eigen::Vector2d r = k.Normalize(Eigen::Vector2d(x, y));
                impl_->ray_x[static_cast<std::size_t>(y) * k.width() + x] = static_cast<float>(r.x());
                impl_->ray_y[static_cast<std::size_t>(y) * k.width() + x] = static_cast<float>(r.y());
            }
        }
    }
    if (config.device == Device::kCuda) {
#if PERCEPT_WITH_CUDA
        if (!CudaAvailable()) PERCEPT_THROW("the CUDA cloud path was asked for, but there is no CUDA device");
        std::vector<float> rays(2 * n);
        for (std::size_t i = 0; i < n; ++i) {
            rays[2 * i] = impl_->ray_x[i];
            rays[2 * i + 1] = impl_->ray_y[i];
        }
        try {
            impl_->cuda = std::make_unique<internal::CudaCloud>(k.width(), k.height(), rays.data());
        } catch (const std::runtime_error& e) {
            PERCEPT_THROW("{}", e.what());
        }
#else
        PERCEPT_THROW("the CUDA cloud path was asked for, but percept was built without CUDA "
                      "(rebuild with nvcc installed, or use the CPU path)");
#endif
    }
}

CloudGenerator::~CloudGenerator() = default;
CloudGenerator::CloudGenerator(CloudGenerator&&) noexcept = default;
CloudGenerator& CloudGenerator::operator=(CloudGenerator&&) noexcept = default;

void CloudGenerator::Process(const DepthImage& depth, const IrImage* ir, const ColorImage* color,
                             PointCloud& out) {
    const int w = intrinsics_.width(), h = intrinsics_.height();
    PERCEPT_ENSURE(depth.width() == w && depth.height() == h && depth.channels() == 1,
                   "depth image is {}x{}x{}, the intrinsics are for {}x{}", depth.width(),
                   depth.height(), depth.channels(), w, h);
    const bool want_ir = config_.color == CloudColor::kIr;
    const bool want_rgb = config_.color == CloudColor::kRgb;
    if (want_ir) {
        PERCEPT_ENSURE(ir && ir->width() == w && ir->height() == h && ir->channels() == 1,
                       "IR-colored clouds need an IR image of the depth image's size ({}x{})", w, h);
    }
    if (want_rgb) {
        PERCEPT_ENSURE(color && color->width() == w && color->height() == h && color->channels() == 3,
                       "RGB-colored clouds need a color image registered to the depth image ({}x{}); "
                       "register it first (RegisterColor)", w, h);
    }
    out.Resize(w, h, config_.color == CloudColor::kNone ? PointCloud::ColorKind::kNone
                                                        : PointCloud::ColorKind::kRgb);
    float ir_lo = 0, ir_hi = 1;
    if (want_ir) Percentiles(*ir, config_.ir_low_percentile, config_.ir_high_percentile, 16, ir_lo, ir_hi);
    const kernels::IrScale ir_scale = kernels::MakeIrScale(static_cast<int>(ir_lo), static_cast<int>(ir_hi));
    const float unit = static_cast<float>(config_.depth_unit_m);
    const float min_m = static_cast<float>(config_.min_range_m), max_m = static_cast<float>(config_.max_range_m);

#if PERCEPT_WITH_CUDA
    if (impl_->cuda) {
        impl_->cuda->Process(depth.data(), want_ir ? ir->data() : nullptr, want_rgb ? color->data() : nullptr,
                             unit, min_m, max_m, want_ir ? 1 : (want_rgb ? 2 : 0), ir_scale.lo,
                             ir_scale.range, ir_scale.scale_q16,
                             out.x().data(), out.y().data(), out.z().data(),
                             config_.color == CloudColor::kNone ? nullptr : out.rgb().data());
        return;
    }
#endif
    const std::uint16_t* d = depth.data();
    const float* rx = impl_->ray_x.data();
    const float* ry = impl_->ray_y.data();
    float* X = out.x().data();
    float* Y = out.y().data();
    float* Z = out.z().data();
    std::uint8_t* rgb = out.rgb().data();
    const std::uint16_t* irp = want_ir ? ir->data() : nullptr;
    const std::uint8_t* col = want_rgb ? color->data() : nullptr;
    const bool pinhole = impl_->pinhole;
    const float* col_x = impl_->col_x.data();
    const float* row_y = impl_->row_y.data();
    auto rows = [&](int y0, int y1) {
        const std::size_t b = static_cast<std::size_t>(y0) * w, e = static_cast<std::size_t>(y1) * w;
        if (pinhole) {
            // Without distortion the rays are a column table and a per-row constant: no
            // per-pixel ray loads, so the loop streams only depth in and the cloud out.
            for (int y = y0; y < y1; ++y) {
                const std::size_t o = static_cast<std::size_t>(y) * w;
                PinholeRow(d + o, col_x, row_y[y], w, unit, min_m, max_m, X + o, Y + o, Z + o);
            }
        } else {
            TableRows(d + b, rx + b, ry + b, e - b, unit, min_m, max_m, X + b, Y + b, Z + b);
        }
        if (irp) {
            IrToRgbRow(irp + b, static_cast<int>(e - b), ir_scale, rgb + 3 * b, true);
        } else if (col) {
            std::copy(col + 3 * b, col + 3 * e, rgb + 3 * b);
        }
    };
    const int threads = config_.threads > 0 ? config_.threads
                                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (threads == 1 || h < 2 * threads) {
        rows(0, h);
        return;
    }
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    const int per = (h + threads - 1) / threads;
    for (int t = 1; t < threads; ++t) {
        const int y0 = t * per, y1 = std::min(h, y0 + per);
        if (y0 < y1) pool.emplace_back(rows, y0, y1);
    }
    rows(0, std::min(h, per));
    for (std::thread& t : pool) t.join();
}

}  // namespace percept::cloud
