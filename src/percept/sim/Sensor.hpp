#pragma once
/// Depth-sensor models: resolution, intrinsics, range, depth noise, missing depth and artefacts,
/// and the conversion of rendered buffers into the images a real sensor delivers.
///
/// Noise models (defaults):
///  - kinect2 (time of flight): axial sigma(z, theta) = 1.5 - 0.5 z + 0.3 z^2
///    + 0.1 z^1.5 theta^2 / (pi/2 - theta)^2 mm (Fankhauser et al., "Kinect v2 for mobile robot
///    navigation: evaluation and modeling", ICAR 2015); flying pixels at depth edges.
///  - kinect1 (structured light): random sigma = 1.43e-3 z^2 m (Khoshelham & Elberink, Sensors
///    2012: ~1.5 mm at 1 m, ~4 cm at 5 m), then disparity quantized to 1/8 pixel with
///    f = 580 px, baseline 0.075 m, so the depth step grows with z^2.
///  - realsense (active stereo): sigma = z^2 * 0.08 px / (f b), f = 385 px, b = 0.05 m.

#include "percept/core/Image.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/Random.hpp"
#include "percept/sim/Renderer.hpp"

#include <optional>
#include <string>

namespace percept::sim {

struct SensorModel {
    enum class Noise { kTimeOfFlight, kStructuredLight, kStereo };

    std::string name;
    Intrinsics depth;      ///< depth / IR imager
    double rate_hz = 30;
    Noise noise = Noise::kTimeOfFlight;
    double min_range_m = 0.5, max_range_m = 6.0;
    double min_cos_incidence = 0.12;  ///< grazing surfaces return no depth
    double dark_ir_albedo = 0.08;     ///< below this infrared reflectance, depth often fails
    double dark_dropout = 0.85;       ///< probability of no depth on a dark surface
    double dropout = 0.002;           ///< random missing pixels elsewhere
    double flying_pixels = 0.5;       ///< ToF: probability that a depth-edge pixel is mixed
    double edge_jump_m = 0.10;        ///< depth difference that makes an edge
    double focal_px = 580, baseline_m = 0.075, subpixel = 0.125;  ///< structured light / stereo
    double noise_scale = 1.0;         ///< multiplies sigma (0: noise-free depth)
    bool has_ir = true;
    double ir_gain = 16000;           ///< IR counts = gain * albedo * cos / z^2

    static SensorModel Kinect2();
    static SensorModel Kinect1();
    static SensorModel RealSense();
    /// kinect2, kinect1 or realsense; nullopt otherwise.
    static std::optional<SensorModel> ByName(const std::string& name);

    /// The random depth error sigma (m) at range z and incidence cosine, before quantization.
    double Sigma(double z, double cos_incidence) const;
    /// The standard deviation of the delivered depth around the truth, quantization included
    /// (sqrt(sigma^2 + step^2 / 12) for structured light). What the noise test checks.
    double ExpectedSigma(double z, double cos_incidence) const;
};

/// Turns rendered buffers into sensor images. `depth_unit_m` converts metres to counts.
/// Depth noise is drawn with Rng::QuickGaussian (unit variance, tails cut at 3.46 sigma).
/// Deterministic for a given `rng` state. Empty output images are skipped (pass nullptr).
struct SensorOutput {
    DepthImage* depth = nullptr;
    IrImage* ir = nullptr;
    ColorImage* color = nullptr;  ///< same size as the buffers (registered color)
};
void Sense(const SensorModel& model, const RenderBuffers& buffers, double depth_unit_m, Rng& rng,
           SensorOutput out);

}  // namespace percept::sim
