#include "percept/cloud/CloudGenerator.hpp"
#include "percept/cloud/DepthFilter.hpp"
#include "percept/cloud/Kernels.hpp"
#include "percept/cloud/Registration.hpp"
#include "percept/sim/Renderer.hpp"
#include "percept/sim/Sensor.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace percept::cloud {
namespace {

DepthImage RandomDepth(int w, int h, std::mt19937& rng) {
    DepthImage d(w, h);
    std::uniform_int_distribution<int> v(0, 9000);
    for (std::size_t i = 0; i < d.size(); ++i) d.data()[i] = static_cast<std::uint16_t>(v(rng));
    return d;
}

TEST(CloudGenerator, UnprojectThenProjectReturnsThePixel) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> f(300, 900), c(-10, 10), k(-0.15, 0.15);
    for (int trial = 0; trial < 8; ++trial) {
        const Intrinsics K(160, 120, f(rng), f(rng), 79.5 + c(rng), 59.5 + c(rng),
                           trial % 2 ? Intrinsics::Distortion{k(rng), k(rng) / 2, 0.002, -0.001, 0, 0, 0, 0}
                                     : Intrinsics::Distortion{});
        CloudConfig cfg;
        cfg.threads = 1 + trial % 3;
        CloudGenerator gen(K, cfg);
        const DepthImage d = RandomDepth(160, 120, rng);
        PointCloud cloud;
        gen.Process(d, nullptr, nullptr, cloud);
        ASSERT_EQ(cloud.width(), 160);
        for (int y = 0; y < 120; ++y) {
            for (int x = 0; x < 160; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * 160 + x;
                const double z = d(x, y) * 0.001;
                if (z < cfg.min_range_m || z > cfg.max_range_m) {
                    EXPECT_FALSE(cloud.IsValid(i));
                    continue;
                }
                ASSERT_TRUE(cloud.IsValid(i));
                const Eigen::Vector3d p = cloud.Point(i).cast<double>();
                EXPECT_NEAR(p.z(), z, 1e-6);
                EXPECT_LT((K.Project(p) - Eigen::Vector2d(x, y)).norm(), 1e-3);
                EXPECT_LT((p - K.Unproject({x, y}, z)).norm(), 1e-5);
            }
        }
    }
}

TEST(CloudGenerator, ThreadCountDoesNotChangeTheResult) {
    std::mt19937 rng(6);
    const Intrinsics K(512, 424, 365, 365, 255.5, 211.5);
    const DepthImage d = RandomDepth(512, 424, rng);
    IrImage ir(512, 424);
    for (std::size_t i = 0; i < ir.size(); ++i) ir.data()[i] = static_cast<std::uint16_t>(rng() % 5000);
    PointCloud ref;
    for (int threads : {1, 2, 3, 0}) {
        CloudConfig cfg;
        cfg.threads = threads;
        cfg.color = CloudColor::kIr;
        CloudGenerator gen(K, cfg);
        PointCloud c;
        gen.Process(d, &ir, nullptr, c);
        if (threads == 1) {
            ref = c;
            continue;
        }
        for (std::size_t i = 0; i < c.size(); ++i) {
            ASSERT_EQ(c.IsValid(i), ref.IsValid(i));
            if (c.IsValid(i)) {
                ASSERT_EQ(c.Point(i), ref.Point(i));
            }
        }
        EXPECT_TRUE(std::equal(c.rgb().begin(), c.rgb().end(), ref.rgb().begin()));
    }
}

TEST(CloudGenerator, ReusesItsOutputBuffers) {
    const Intrinsics K(64, 48, 60, 60, 31.5, 23.5);
    CloudGenerator gen(K);
    DepthImage d(64, 48, 1, 1500);
    PointCloud c;
    gen.Process(d, nullptr, nullptr, c);
    const float* x = c.x().data();
    gen.Process(d, nullptr, nullptr, c);
    EXPECT_EQ(c.x().data(), x);
}

TEST(CloudGenerator, BadInputIsAClearErrorOrAnEmptyResult) {
    const Intrinsics K(64, 48, 60, 60, 31.5, 23.5);
    CloudGenerator gen(K);
    PointCloud c;
    EXPECT_ERROR_CONTAINS(gen.Process(DepthImage(32, 48), nullptr, nullptr, c), "depth image is 32x48x1, the intrinsics are for 64x48");
    CloudConfig ir_cfg;
    ir_cfg.color = CloudColor::kIr;
    CloudGenerator with_ir(K, ir_cfg);
    EXPECT_ERROR_CONTAINS(with_ir.Process(DepthImage(64, 48), nullptr, nullptr, c), "need an IR image");
    const IrImage small(10, 10);
    EXPECT_ERROR_CONTAINS(with_ir.Process(DepthImage(64, 48), &small, nullptr, c), "need an IR image");
    CloudConfig rgb_cfg;
    rgb_cfg.color = CloudColor::kRgb;
    CloudGenerator with_rgb(K, rgb_cfg);
    const ColorImage big(128, 96, 3);
    EXPECT_ERROR_CONTAINS(with_rgb.Process(DepthImage(64, 48), nullptr, &big, c), "registered to the depth image");
    // All-invalid depth: a cloud with no valid point, not an error.
    gen.Process(DepthImage(64, 48, 1, 0), nullptr, nullptr, c);
    EXPECT_EQ(c.size(), 64u * 48u);
    EXPECT_EQ(c.CountValid(), 0u);
    gen.Process(DepthImage(64, 48, 1, 65535), nullptr, nullptr, c);  // beyond max range
    EXPECT_EQ(c.CountValid(), 0u);
    // Bad settings.
    CloudConfig bad;
    bad.depth_unit_m = 0;
    EXPECT_ERROR_CONTAINS(CloudGenerator(K, bad), "depth_unit_m must be > 0");
    bad = CloudConfig{};
    bad.max_range_m = 0.1;
    EXPECT_ERROR_CONTAINS(CloudGenerator(K, bad), "min_range_m < max_range_m");
    EXPECT_ERROR_CONTAINS(CloudGenerator(Intrinsics(), {}), "intrinsics are not set");
    EXPECT_ERROR_CONTAINS(Intrinsics(64, 48, 0, 60, 31.5, 23.5), "focal lengths");
    EXPECT_ERROR_CONTAINS(Intrinsics(64, 48, -60, 60, 31.5, 23.5), "focal lengths");
}

TEST(CloudGenerator, CudaIsRefusedClearlyWhenAbsent) {
    if (CudaAvailable()) GTEST_SKIP() << "a CUDA device is present (" << CudaStatus() << ")";
    CloudConfig cfg;
    cfg.device = Device::kCuda;
    EXPECT_ERROR_CONTAINS(CloudGenerator(Intrinsics(64, 48, 60, 60, 31.5, 23.5), cfg), "CUDA cloud path was asked for");
    EXPECT_TRUE(CudaStatus() == "built without CUDA" || CudaStatus() == "no CUDA device");
}

TEST(CloudGenerator, CudaAgreesWithTheCpu) {
    if (!CudaAvailable()) GTEST_SKIP() << "CUDA path not testable here: " << CudaStatus();
    std::mt19937 rng(7);
    for (const Intrinsics& K : {Intrinsics(512, 424, 365.5, 365.5, 255.5, 211.5, {0.09, -0.27, 0, 0, 0.09, 0, 0, 0}),
                                Intrinsics(640, 480, 525, 525, 319.5, 239.5)}) {
        const DepthImage d = RandomDepth(K.width(), K.height(), rng);
        IrImage ir(K.width(), K.height());
        ColorImage col(K.width(), K.height(), 3);
        for (std::size_t i = 0; i < ir.size(); ++i) ir.data()[i] = static_cast<std::uint16_t>(rng() % 9000);
        for (std::size_t i = 0; i < col.size(); ++i) col.data()[i] = static_cast<std::uint8_t>(rng());
        for (CloudColor mode : {CloudColor::kNone, CloudColor::kIr, CloudColor::kRgb}) {
            CloudConfig cpu_cfg;
            cpu_cfg.color = mode;
            CloudConfig gpu_cfg = cpu_cfg;
            gpu_cfg.device = Device::kCuda;
            CloudGenerator cpu(K, cpu_cfg), gpu(K, gpu_cfg);
            PointCloud a, b;
            for (int rep = 0; rep < 2; ++rep) {  // the second frame reuses the device buffers
                cpu.Process(d, &ir, &col, a);
                gpu.Process(d, &ir, &col, b);
                ASSERT_EQ(a.size(), b.size());
                for (std::size_t i = 0; i < a.size(); ++i) {
                    ASSERT_EQ(a.IsValid(i), b.IsValid(i)) << i;
                    if (a.IsValid(i)) {
                        ASSERT_LT((a.Point(i) - b.Point(i)).cwiseAbs().maxCoeff(), 1e-5f) << i;
                    }
                }
                EXPECT_TRUE(std::equal(a.rgb().begin(), a.rgb().end(), b.rgb().begin()));
            }
        }
    }
}

TEST(IrRescale, RobustPercentileStretch) {
    IrImage ir(100, 100);
    for (int i = 0; i < 10000; ++i) ir.data()[i] = static_cast<std::uint16_t>(1000 + i / 10);  // 1000..1999
    ir.data()[0] = 0;       // dead pixel: ignored
    ir.data()[1] = 65535;   // saturated: does not set the scale
    Image<std::uint8_t> out;
    RescaleIr(ir, 1, 99, out);
    EXPECT_EQ(out.data()[2], 0);
    EXPECT_EQ(out.data()[9999], 255);
    EXPECT_NEAR(out.data()[5000], 128, 3);  // the middle of the range
    EXPECT_EQ(out.data()[1], 255);
    EXPECT_ERROR_CONTAINS(RescaleIr(ir, 50, 10, out), "percentiles");
    RescaleIr(IrImage(4, 4), 1, 99, out);  // all dead: no crash
    EXPECT_EQ(out.width(), 4);
}

TEST(IrRescale, SimdAndScalarRowsAgreeExactly) {
    std::mt19937 rng(8);
    std::vector<std::uint16_t> ir(517);  // not a multiple of 16
    for (auto& v : ir) v = static_cast<std::uint16_t>(rng());
    for (const auto& [lo, hi] : std::vector<std::pair<int, int>>{{0, 65535}, {1000, 1100}, {1000, 1255}, {1000, 1256},
                                                                {200, 9000}, {60000, 65535}, {5, 6}}) {
        const kernels::IrScale sc = kernels::MakeIrScale(lo, hi);
        std::vector<std::uint8_t> a(3 * ir.size()), b(3 * ir.size());
        IrToRgbRow(ir.data(), static_cast<int>(ir.size()), sc, a.data(), true);
        IrToRgbRow(ir.data(), static_cast<int>(ir.size()), sc, b.data(), false);
        EXPECT_EQ(a, b) << lo << ".." << hi;
        for (std::size_t i = 0; i < ir.size(); ++i) {
            ASSERT_EQ(a[3 * i], a[3 * i + 1]);
            ASSERT_EQ(a[3 * i], a[3 * i + 2]);
            if (ir[i] <= lo) {
                ASSERT_EQ(a[3 * i], 0);
            }
            if (ir[i] >= hi) {
                ASSERT_EQ(a[3 * i], 255);
            }
        }
    }
}

// A simulated wall (and optionally a nearer box) in front of a Kinect v2.
DepthImage SimulatedWall(double noise_scale, double flying, bool with_step, std::uint64_t seed) {
    sim::SensorModel m = sim::SensorModel::Kinect2();
    m.noise_scale = noise_scale;
    m.flying_pixels = flying;
    m.dropout = 0;
    const sim::RayTable rays(m.depth);
    std::vector<sim::Drawable> items(with_step ? 2 : 1);
    items[0].shape = sim::MakeBox({0, 0, 2.05f}, Eigen::Matrix3f::Identity(), {30, 30, 0.05f});
    if (with_step) items[1].shape = sim::MakeBox({-2.5f, 0, 1.05f}, Eigen::Matrix3f::Identity(), {2.5f, 5, 0.05f});
    sim::RenderBuffers b;
    b.Reset(m.depth.width(), m.depth.height());
    sim::Render(rays, Eigen::Isometry3f::Identity(), items, b);
    Rng rng(seed);
    DepthImage d;
    sim::SensorOutput out;
    out.depth = &d;
    sim::Sense(m, b, 0.001, rng, out);
    return d;
}

double SigmaMm(const DepthImage& d, double truth_mm) {
    double s2 = 0;
    int n = 0;
    for (int y = 150; y < 270; ++y)
        for (int x = 300; x < 420; ++x) {
            if (d(x, y) == 0) continue;
            s2 += std::pow(d(x, y) - truth_mm, 2);
            ++n;
        }
    return std::sqrt(s2 / n);
}

TEST(DepthFilter, SmoothingReducesNoiseOnAPlane) {
    const DepthImage noisy = SimulatedWall(1.0, 0.0, false, 1);
    DepthFilter filter;
    DepthImage out;
    filter.Apply(noisy, out);
    const double before = SigmaMm(noisy, 2000), after = SigmaMm(out, 2000);
    EXPECT_GT(before, 1.0);
    EXPECT_LT(after, before / 2) << before << " -> " << after;
}

TEST(DepthFilter, EdgesStaySharpAndFlyingPixelsGo) {
    const DepthImage clean = SimulatedWall(0.0, 0.0, true, 2);
    const DepthImage flying = SimulatedWall(0.0, 1.0, true, 2);
    auto mixed = [](const DepthImage& d) {
        int n = 0;
        for (std::size_t i = 0; i < d.size(); ++i) n += d.data()[i] > 1010 && d.data()[i] < 1990;
        return n;
    };
    EXPECT_EQ(mixed(clean), 0);
    ASSERT_GT(mixed(flying), 100);
    DepthFilter filter;
    DepthImage out;
    const DepthFilterStats stats = filter.Apply(flying, out);
    EXPECT_GE(stats.flying_removed, static_cast<std::size_t>(0.9 * mixed(flying)));
    EXPECT_LT(mixed(out), mixed(flying) / 10);
    // Away from the edge nothing was removed.
    int kept = 0, total = 0;
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x) {
            if (std::abs(x - 256) < 4) continue;
            ++total;
            kept += out(x, y) != 0;
        }
    EXPECT_EQ(kept, total);
    DepthFilterConfig bad;
    bad.radius_px = 0;
    EXPECT_ERROR_CONTAINS(DepthFilter{bad}, "radius_px");
}

TEST(DepthFilter, RangeLimitsAreCounted) {
    DepthImage d(10, 10, 1, 2000);
    d(0, 0) = 100;    // 0.1 m: too near
    d(1, 0) = 20000;  // 20 m: too far
    DepthFilterConfig c;
    c.smooth = false;
    c.remove_flying_pixels = false;
    DepthFilter f(c);
    DepthImage out;
    EXPECT_EQ(f.Apply(d, out).out_of_range, 2u);
    EXPECT_EQ(out(0, 0), 0);
    EXPECT_EQ(out(1, 0), 0);
    EXPECT_EQ(out(2, 0), 2000);
}

// A depth camera and a color camera 5 cm to its right see a red box in front of a blue wall:
// the wall beside the box that the color camera cannot see gets no color.
TEST(ColorRegistration, ColorsVisiblePointsAndLeavesOccludedOnesBlack) {
    const Intrinsics dk(320, 240, 230, 230, 159.5, 119.5), ck(640, 480, 460, 460, 319.5, 239.5);
    Isometry3d T_depth_color = Isometry3d::Identity();
    T_depth_color.translation() = Eigen::Vector3d(0.05, 0, 0);
    std::vector<sim::Drawable> items(2);
    items[0].shape = sim::MakeBox({0, 0, 3.05f}, Eigen::Matrix3f::Identity(), {20, 20, 0.05f});
    items[0].albedo = {0, 0, 1};
    items[1].shape = sim::MakeBox({0, 0, 1.05f}, Eigen::Matrix3f::Identity(), {0.2f, 0.2f, 0.05f});
    items[1].albedo = {1, 0, 0};
    // Depth from the depth camera, exact.
    sim::RenderBuffers db;
    db.Reset(320, 240);
    sim::Render(sim::RayTable(dk), Eigen::Isometry3f::Identity(), items, db);
    DepthImage depth(320, 240);
    for (std::size_t i = 0; i < depth.size(); ++i) depth.data()[i] = static_cast<std::uint16_t>(std::lround(db.z[i] * 1000));
    // Color from the color camera.
    sim::RenderBuffers cb;
    cb.Reset(640, 480);
    Eigen::Isometry3f T_color_world = Eigen::Isometry3f::Identity();
    T_color_world.translation() = Eigen::Vector3f(-0.05f, 0, 0);
    sim::Render(sim::RayTable(ck), T_color_world, items, cb);
    ColorImage color(640, 480, 3);
    std::copy(cb.rgb.begin(), cb.rgb.end(), color.data());

    CloudGenerator gen(dk);
    PointCloud cloud;
    gen.Process(depth, nullptr, nullptr, cloud);
    ColorRegistration reg(dk, ck, T_depth_color.inverse());
    ColorImage registered;
    const RegistrationStats stats = reg.Register(cloud, color, registered);
    EXPECT_GT(stats.occluded, 50u);
    // A pixel is near the outline when a depth edge is within 3 pixels.
    auto near_edge = [&](int x, int y) {
        for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx) {
                const int u = std::clamp(x + dx, 0, 319), v = std::clamp(y + dy, 0, 239);
                if ((depth(u, v) < 1500) != (depth(x, y) < 1500)) return true;
            }
        return false;
    };
    int wrong_inside = 0, wrong_edge = 0;
    for (int y = 0; y < 240; ++y) {
        for (int x = 0; x < 320; ++x) {
            const std::uint8_t* c = &registered(x, y, 0);
            const bool box = depth(x, y) < 1500;
            if (c[0] == 0 && c[1] == 0 && c[2] == 0) continue;  // no color: occluded
            if (box ? (c[0] < 200 || c[2] > 50) : (c[2] < 200 || c[0] > 50)) ++(near_edge(x, y) ? wrong_edge : wrong_inside);
        }
    }
    EXPECT_EQ(wrong_inside, 0);
    EXPECT_LT(wrong_edge, 0.01 * stats.colored);  // outline pixels where colors mix
    EXPECT_GT(stats.colored, 0.9 * 320 * 240);
    EXPECT_ERROR_CONTAINS(reg.Register(cloud, ColorImage(10, 10, 3), registered), "color intrinsics are for 640x480");
}

}  // namespace
}  // namespace percept::cloud
