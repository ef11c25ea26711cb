#include "percept/sim/Sensor.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace percept::sim {

SensorModel SensorModel::Kinect2() {
    SensorModel m;
    m.name = "kinect2";
    m.depth = Intrinsics(512, 424, 365.5, 365.5, 255.5, 211.5);
    m.noise = Noise::kTimeOfFlight;
    // The datasheet's 4.5 m is where accuracy is specified; depth stays usable to about 6 m.
    m.min_range_m = 0.5;
    m.max_range_m = 6.0;
    return m;
}

SensorModel SensorModel::Kinect1() {
    SensorModel m;
    m.name = "kinect1";
    m.depth = Intrinsics(640, 480, 525.0, 525.0, 319.5, 239.5);
    m.noise = Noise::kStructuredLight;
    m.min_range_m = 0.5;
    m.max_range_m = 4.0;
    m.flying_pixels = 0.0;
    m.focal_px = 580;
    m.baseline_m = 0.075;
    m.subpixel = 0.125;
    m.ir_gain = 9000;
    return m;
}

SensorModel SensorModel::RealSense() {
    SensorModel m;
    m.name = "realsense";
    m.depth = Intrinsics(640, 480, 385.0, 385.0, 319.5, 239.5);
    m.noise = Noise::kStereo;
    m.min_range_m = 0.3;
    m.max_range_m = 6.0;
    m.flying_pixels = 0.0;
    m.focal_px = 385;
    m.baseline_m = 0.05;
    m.subpixel = 0.08;
    m.dark_dropout = 0.5;
    m.ir_gain = 7000;
    return m;
}

std::optional<SensorModel> SensorModel::ByName(const std::string& name) {
    if (name == "kinect2") return Kinect2();
    if (name == "kinect1") return Kinect1();
    if (name == "realsense") return RealSense();
    return std::nullopt;
}

double SensorModel::Sigma(double z, double cos_incidence) const {
    double s = 0;
    switch (noise) {
        case Noise::kTimeOfFlight: {
            s = 1e-3 * (1.5 - 0.5 * z + 0.3 * z * z);
            if (cos_incidence < 0.9) {  // the angle term is below 1 % of sigma above this
                const double theta = std::acos(std::clamp(cos_incidence, 0.0, 1.0));
                const double g = std::min(theta * theta / std::pow(1.5707963 - theta, 2), 50.0);
                s += 1e-4 * z * std::sqrt(z) * g;
            }
            break;
        }
        case Noise::kStructuredLight: s = 1.43e-3 * z * z; break;
        case Noise::kStereo: s = z * z * subpixel / (focal_px * baseline_m); break;
    }
    return noise_scale * s;
}

double SensorModel::ExpectedSigma(double z, double cos_incidence) const {
    const double s = Sigma(z, cos_incidence);
    if (noise != Noise::kStructuredLight) return s;
    const double step = z * z * subpixel / (focal_px * baseline_m);
    return std::sqrt(s * s + step * step / 12.0);
}

namespace {

// sigma(z, cos) for time of flight is a + b z + c z^2 + d z^1.5 g(theta): tabulate g over cos.
struct AngleTable {
    std::array<float, 1025> g{};
    AngleTable() {
        for (int i = 0; i <= 1024; ++i) {
            const double theta = std::acos(i / 1024.0);
            g[i] = static_cast<float>(std::min(theta * theta / std::pow(1.5707963 - theta, 2), 50.0));
        }
    }
};

float Uniform16(std::uint64_t r, int slot) {
    return static_cast<float>((r >> (16 * slot)) & 0xffff) * (1.0f / 65536.0f);
}

}  // namespace

void Sense(const SensorModel& m, const RenderBuffers& b, double unit_m, Rng& rng, SensorOutput out) {
    static const AngleTable angle;
    const int w = b.width, h = b.height;
    const std::size_t n = b.size();
    if (out.depth) out.depth->Resize(w, h);
    if (out.ir) out.ir->Resize(w, h);
    if (out.color) out.color->Resize(w, h, 3);
    const double fb = m.focal_px * m.baseline_m;
    const float inv_unit = static_cast<float>(1.0 / unit_m);
    const float min_r = static_cast<float>(m.min_range_m), max_r = static_cast<float>(m.max_range_m);
    const float ns = static_cast<float>(m.noise_scale);
    const bool tof = m.noise == SensorModel::Noise::kTimeOfFlight;
    const bool sl = m.noise == SensorModel::Noise::kStructuredLight;
    const float stereo_k = static_cast<float>(m.subpixel / fb);
    const float gain = static_cast<float>(m.ir_gain);
    (void)n;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        float z = b.z[i];
        const float cosi = b.cos_incidence[i];
        const float ir_albedo = b.ir_albedo[i];
        const std::uint64_t r = rng.Next();  // uniforms: color noise (3), chances (1)
        // Glass: most rays pass through, some return a noisy reflection, some nothing.
        bool glass_hit = false;
        if (b.glass_z[i] > 0.0f && (z == 0.0f || b.glass_z[i] < z)) {
            const double u = rng.Uniform();
            if (u < 0.25) {
                z = b.glass_z[i] + static_cast<float>(0.03 * rng.QuickGaussian());
                glass_hit = true;
            } else if (u < 0.45) {
                z = 0.0f;
            }
        }
        if (out.ir) {
            float v = 5.0f + 3.0f * std::abs(static_cast<float>(rng.QuickGaussian()));
            if (z > 0.0f) {
                const float zz = std::max(0.3f, z);
                v = gain * ir_albedo * cosi / (zz * zz);
                v += (0.03f * v + 8.0f) * static_cast<float>(rng.QuickGaussian());
            }
            (*out.ir).data()[i] = static_cast<std::uint16_t>(std::clamp(v, 0.0f, 65535.0f));
        }
        if (out.color) {
            const float shade = b.shade[i];
            for (int c = 0; c < 3; ++c) {  // uniform noise, sigma 2 per channel
                const float v = b.rgb[3 * i + c] * shade + (Uniform16(r, c) - 0.5f) * 6.93f;
                (*out.color).data()[3 * i + c] = static_cast<std::uint8_t>(std::clamp(v, 0.0f, 255.0f));
            }
        }
        if (!out.depth) continue;
        bool valid = z > 0.0f && z >= min_r && z <= max_r;
        if (valid && !glass_hit && cosi < m.min_cos_incidence) valid = false;
        const float chance = Uniform16(r, 3);
        if (valid && ir_albedo < m.dark_ir_albedo && chance < m.dark_dropout) valid = false;
        if (valid && chance > 1.0 - m.dropout) valid = false;
        std::uint16_t counts = 0;
        if (valid) {
            double d = z;
            // Flying pixels (ToF): a pixel on a depth edge mixes foreground and background.
            if (m.flying_pixels > 0) {
                const std::size_t nb[2] = {x + 1 < w ? i + 1 : i, y + 1 < h ? i + w : i};
                for (std::size_t j : nb) {
                    const float zn = b.z[j];
                    if (zn > 0.0f && std::abs(zn - z) > m.edge_jump_m && rng.Chance(m.flying_pixels)) {
                        d = z + rng.Uniform(0.2, 0.8) * (zn - z);
                        break;
                    }
                }
            }
            float sigma;
            if (tof) {
                sigma = 1e-3f * (1.5f - 0.5f * z + 0.3f * z * z);
                if (cosi < 0.9f) sigma += 1e-4f * z * std::sqrt(z) * angle.g[static_cast<int>(cosi * 1024.0f)];
            } else if (sl) {
                sigma = 1.43e-3f * z * z;
            } else {
                sigma = z * z * stereo_k;
            }
            d += ns * sigma * rng.QuickGaussian();
            if (sl && d > 0) {
                const double disparity = fb / d;
                d = fb / (std::round(disparity / m.subpixel) * m.subpixel);
            }
            const double c = std::round(d * inv_unit);
            counts = c >= 1 && c <= 65535 ? static_cast<std::uint16_t>(c) : 0;
        }
        (*out.depth).data()[i] = counts;
      }
    }
}

}  // namespace percept::sim
