#include "percept/sim/Renderer.hpp"
#include "percept/sim/Sensor.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace percept::sim {
namespace {

Eigen::Isometry3f Identity() { return Eigen::Isometry3f::Identity(); }

TEST(Shapes, IntersectionsMatchGeometry) {
    Eigen::Vector3f n;
    const Eigen::Vector3f o(0, 0, 0), d(0, 0, 1);
    EXPECT_NEAR(Intersect(MakeEllipsoid({0, 0, 5}, Eigen::Matrix3f::Identity(), {1, 1, 2}), o, d, 0.01f, n), 3.0f, 1e-5);
    EXPECT_NEAR(n.z(), -1.0f, 1e-5);
    EXPECT_NEAR(Intersect(MakeBox({0, 0, 4}, Eigen::Matrix3f::Identity(), {1, 1, 0.5f}), o, d, 0.01f, n), 3.5f, 1e-5);
    EXPECT_NEAR(Intersect(MakeCapsule({-1, 0, 3}, {1, 0, 3}, 0.5f), o, d, 0.01f, n), 2.5f, 1e-5);  // side
    EXPECT_NEAR(Intersect(MakeCapsule({0, 0, 3}, {0, 0, 6}, 0.5f), o, d, 0.01f, n), 2.5f, 1e-5);   // end cap
    EXPECT_LT(Intersect(MakeCapsule({2, 0, 3}, {3, 0, 3}, 0.5f), o, d, 0.01f, n), 0.0f);          // miss
    EXPECT_LT(Intersect(MakeBox({0, 0, -4}, Eigen::Matrix3f::Identity(), {1, 1, 1}), o, d, 0.01f, n), 0.0f);  // behind
}

std::vector<Drawable> Scene3() {
    std::vector<Drawable> items(4);
    items[0].shape = MakeBox({0, 0.6f, 3}, Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitY()).toRotationMatrix(), {2, 0.2f, 1});
    items[1].shape = MakeCapsule({-0.5f, -0.3f, 2}, {0.4f, 0.2f, 2.5f}, 0.15f);
    items[2].shape = MakeEllipsoid({0.3f, -0.2f, 1.6f}, Eigen::Matrix3f::Identity(), {0.2f, 0.3f, 0.1f});
    items[3].shape = MakeBox({0, 0, 6}, Eigen::Matrix3f::Identity(), {5, 5, 0.1f});
    for (std::size_t i = 0; i < items.size(); ++i) items[i].object = static_cast<std::uint16_t>(i + 1);
    return items;
}

TEST(Renderer, CullingGivesExactlyTheNaiveResult) {
    const RayTable rays(Intrinsics(160, 120, 120, 120, 79.5, 59.5));
    const auto items = Scene3();
    RenderBuffers fast, naive;
    fast.Reset(160, 120);
    naive.Reset(160, 120);
    Render(rays, Identity(), items, fast);
    RenderOptions all;
    all.no_culling = true;
    Render(rays, Identity(), items, naive, all);
    EXPECT_EQ(fast.z, naive.z);
    EXPECT_EQ(fast.object, naive.object);
    // Every object shows up.
    for (std::uint16_t id = 1; id <= 4; ++id) {
        EXPECT_NE(std::count(fast.object.begin(), fast.object.end(), id), 0) << id;
    }
}

TEST(Renderer, PlaneDepthIsExactAlongTheOpticalAxis) {
    const Intrinsics k(64, 48, 50, 50, 31.5, 23.5);
    const RayTable rays(k);
    std::vector<Drawable> wall(1);
    wall[0].shape = MakeBox({0, 0, 2.1f}, Eigen::Matrix3f::Identity(), {10, 10, 0.1f});  // face at z = 2
    RenderBuffers b;
    b.Reset(64, 48);
    Render(rays, Identity(), wall, b);
    for (float z : b.z) EXPECT_NEAR(z, 2.0f, 1e-5);  // z, not ray length, even at the corners
}

// A Kinect v2-like view of `items`, rendered and sensed.
DepthImage SenseItems(const SensorModel& m, const std::vector<Drawable>& items, std::uint64_t seed,
                      double unit_m = 0.001) {
    const RayTable rays(m.depth);
    RenderBuffers b;
    b.Reset(m.depth.width(), m.depth.height());
    Render(rays, Identity(), items, b);
    Rng rng(seed);
    DepthImage d;
    SensorOutput out;
    out.depth = &d;
    Sense(m, b, unit_m, rng, out);
    return d;
}

struct Measured {
    double bias = 0, sigma = 0;
    std::size_t valid = 0;
};

Measured MeasureWall(const SensorModel& m, double z, std::uint64_t seed) {
    const RayTable rays(m.depth);
    std::vector<Drawable> wall(1);
    wall[0].shape = MakeBox({0, 0, static_cast<float>(z) + 0.05f}, Eigen::Matrix3f::Identity(), {20, 20, 0.05f});
    wall[0].ir_albedo = 0.6f;
    RenderBuffers b;
    b.Reset(m.depth.width(), m.depth.height());
    Render(rays, Identity(), wall, b);
    Measured r;
    double sum = 0, sum2 = 0;
    for (int frame = 0; frame < 4; ++frame) {
        Rng rng(seed + frame);
        DepthImage d;
        SensorOutput out;
        out.depth = &d;
        Sense(m, b, 0.0001, rng, out);  // 0.1 mm units so that rounding does not matter
        for (std::size_t i = 0; i < d.size(); ++i) {
            // Only the centre, where the incidence is near normal.
            const int x = static_cast<int>(i % d.width()), y = static_cast<int>(i / d.width());
            if (std::abs(x - d.width() / 2) > 60 || std::abs(y - d.height() / 2) > 60 || d.data()[i] == 0) continue;
            const double e = d.data()[i] * 0.0001 - z;
            sum += e;
            sum2 += e * e;
            ++r.valid;
        }
    }
    r.bias = sum / r.valid;
    r.sigma = std::sqrt(sum2 / r.valid - r.bias * r.bias);
    return r;
}

TEST(Sensor, NoiseStatisticsMatchTheModelByRange) {
    for (const SensorModel& m : {SensorModel::Kinect2(), SensorModel::Kinect1(), SensorModel::RealSense()}) {
        for (double z : {1.0, 2.0, 3.0, 4.0}) {
            if (z > m.max_range_m) continue;
            const Measured r = MeasureWall(m, z, 99);
            // cos of incidence at the image centre region is > 0.97; use the model there.
            const double expected = m.ExpectedSigma(z, 0.985);
            EXPECT_NEAR(r.sigma, expected, 0.10 * expected) << m.name << " z=" << z;
            EXPECT_LT(std::abs(r.bias), 0.10 * expected + 1e-4) << m.name << " z=" << z;
            EXPECT_GT(r.valid, 40000u);
        }
    }
}

TEST(Sensor, RangeDarkSurfacesAndGrazingAnglesGiveNoDepth) {
    SensorModel m = SensorModel::Kinect2();
    auto valid_fraction = [&](float z, float ir_albedo, const Eigen::Matrix3f& R) {
        std::vector<Drawable> wall(1);
        wall[0].shape = MakeBox({0, 0, z + 0.05f}, R, {30, 30, 0.05f});
        wall[0].ir_albedo = ir_albedo;
        const DepthImage d = SenseItems(m, wall, 3);
        return static_cast<double>(std::count_if(d.data(), d.data() + d.size(), [](std::uint16_t v) { return v > 0; })) / d.size();
    };
    EXPECT_GT(valid_fraction(2.0f, 0.6f, Eigen::Matrix3f::Identity()), 0.99);
    EXPECT_EQ(valid_fraction(0.3f, 0.6f, Eigen::Matrix3f::Identity()), 0.0);   // too near
    EXPECT_EQ(valid_fraction(7.0f, 0.6f, Eigen::Matrix3f::Identity()), 0.0);   // too far
    EXPECT_NEAR(valid_fraction(2.0f, 0.02f, Eigen::Matrix3f::Identity()), 1 - m.dark_dropout, 0.02);  // dark
    const Eigen::Matrix3f grazing = Eigen::AngleAxisf(1.52f, Eigen::Vector3f::UnitY()).toRotationMatrix();
    EXPECT_LT(valid_fraction(2.0f, 0.6f, grazing), 0.01);
}

TEST(Sensor, FlyingPixelsAppearOnlyAtDepthEdges) {
    SensorModel m = SensorModel::Kinect2();
    m.noise_scale = 0;
    m.dropout = 0;
    std::vector<Drawable> items(2);
    items[0].shape = MakeBox({0, 0, 3.05f}, Eigen::Matrix3f::Identity(), {30, 30, 0.05f});
    items[1].shape = MakeBox({-2.5f, 0, 1.55f}, Eigen::Matrix3f::Identity(), {2.5f, 5, 0.05f});  // left half at 1.5 m
    const DepthImage d = SenseItems(m, items, 4);
    int mixed = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const int v = d.data()[i];
        if (v == 1500 || v == 3000 || v == 0) continue;
        ++mixed;
        const int x = static_cast<int>(i % d.width());
        EXPECT_NEAR(x, 255.5, 3) << "a mixed depth away from the edge";  // the edge is at the image centre
        EXPECT_GT(v, 1500);
        EXPECT_LT(v, 3000);
    }
    EXPECT_GT(mixed, 50);
}

}  // namespace
}  // namespace percept::sim
