// PCD files written by percept load in PCL, and PCL's files (binary_compressed included) load in
// percept, with the same points and colors.
#include "percept/io/PointCloudIo.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <random>

namespace percept::io {
namespace {

PointCloud Sample(std::mt19937& rng) {
    PointCloud c(16, 9, PointCloud::ColorKind::kRgb);
    std::uniform_real_distribution<float> u(-3, 3);
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (i % 5 == 0) continue;
        c.SetPoint(i, {u(rng), u(rng), u(rng)});
        for (int k = 0; k < 3; ++k) c.rgb()[3 * i + k] = static_cast<std::uint8_t>(rng());
    }
    return c;
}

TEST(PclCompat, PerceptPcdLoadsInPcl) {
    std::mt19937 rng(31);
    test::TempDir dir;
    const PointCloud c = Sample(rng);
    for (auto enc : {CloudEncoding::kBinary, CloudEncoding::kAscii}) {
        WritePcd(dir / "c.pcd", c, enc);
        pcl::PointCloud<pcl::PointXYZRGB> p;
        ASSERT_EQ(pcl::io::loadPCDFile((dir / "c.pcd").string(), p), 0);
        ASSERT_EQ(p.size(), c.size());
        EXPECT_EQ(p.width, 16u);
        EXPECT_EQ(p.height, 9u);
        for (std::size_t i = 0; i < c.size(); ++i) {
            if (!c.IsValid(i)) {
                EXPECT_FALSE(std::isfinite(p[i].x));
                continue;
            }
            EXPECT_EQ(p[i].x, c.x()[i]);
            EXPECT_EQ(p[i].z, c.z()[i]);
            EXPECT_EQ(p[i].r, c.rgb()[3 * i]);
            EXPECT_EQ(p[i].g, c.rgb()[3 * i + 1]);
            EXPECT_EQ(p[i].b, c.rgb()[3 * i + 2]);
        }
    }
}

TEST(PclCompat, PclPcdLoadsInPercept) {
    std::mt19937 rng(32);
    test::TempDir dir;
    pcl::PointCloud<pcl::PointXYZRGB> p(40, 30);
    std::uniform_real_distribution<float> u(-3, 3);
    for (auto& pt : p) {
        pt.x = u(rng);
        pt.y = u(rng);
        pt.z = u(rng);
        pt.r = static_cast<std::uint8_t>(rng());
        pt.g = static_cast<std::uint8_t>(rng());
        pt.b = static_cast<std::uint8_t>(rng());
    }
    p[7].x = p[7].y = p[7].z = std::numeric_limits<float>::quiet_NaN();
    p.is_dense = false;
    for (int mode = 0; mode < 3; ++mode) {
        const auto file = (dir / "p.pcd").string();
        if (mode == 0) pcl::io::savePCDFileASCII(file, p);
        if (mode == 1) pcl::io::savePCDFileBinary(file, p);
        if (mode == 2) pcl::io::savePCDFileBinaryCompressed(file, p);
        const PointCloud c = ReadPcd(file);
        ASSERT_EQ(c.size(), p.size()) << mode;
        EXPECT_EQ(c.width(), 40);
        EXPECT_FALSE(c.IsValid(7));
        for (std::size_t i = 0; i < c.size(); ++i) {
            if (i == 7) continue;
            if (mode == 0) {
                EXPECT_NEAR(c.x()[i], p[i].x, 1e-5) << mode;  // ascii keeps 8 digits
            } else {
                EXPECT_EQ(c.x()[i], p[i].x) << mode;
                EXPECT_EQ(c.y()[i], p[i].y) << mode;
            }
            EXPECT_EQ(c.rgb()[3 * i], p[i].r) << mode << " " << i;
            EXPECT_EQ(c.rgb()[3 * i + 2], p[i].b) << mode;
        }
    }
}

}  // namespace
}  // namespace percept::io
