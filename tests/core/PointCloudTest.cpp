#include "percept/core/PointCloud.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace percept {
namespace {

TEST(PointCloud, StartsInvalidAndOrganized) {
    PointCloud c(4, 3, PointCloud::ColorKind::kRgb);
    EXPECT_EQ(c.size(), 12u);
    EXPECT_TRUE(c.organized());
    EXPECT_EQ(c.CountValid(), 0u);
    EXPECT_EQ(c.rgb().size(), 36u);
    EXPECT_TRUE(c.intensity().empty());
    c.SetPoint(5, {1, 2, 3});
    EXPECT_TRUE(c.IsValid(5));
    EXPECT_EQ(c.CountValid(), 1u);
}

TEST(PointCloud, PartiallyNanPointIsInvalid) {
    PointCloud c(1, 1);
    c.SetPoint(0, {1, NAN, 3});
    EXPECT_FALSE(c.IsValid(0));
    c.SetPoint(0, {1, 2, INFINITY});
    EXPECT_FALSE(c.IsValid(0));
}

TEST(PointCloud, TransformMovesValidPointsOnly) {
    PointCloud c(2, 1);
    c.SetPoint(0, {1, 0, 0});
    const Isometry3d T = PlanarPose(0, 0, M_PI / 2) * Eigen::Translation3d(0, 0, 1);
    c.Transform(T);
    EXPECT_LT((c.Point(0) - Eigen::Vector3f(0, 1, 1)).norm(), 1e-6);
    EXPECT_FALSE(c.IsValid(1));
}

TEST(PointCloud, CompactedDropsInvalidKeepsColors) {
    PointCloud c(3, 1, PointCloud::ColorKind::kIntensity);
    c.SetPoint(0, {1, 1, 1});
    c.intensity()[0] = 10;
    c.SetPoint(2, {2, 2, 2});
    c.intensity()[2] = 20;
    const PointCloud d = c.Compacted();
    ASSERT_EQ(d.size(), 2u);
    EXPECT_FALSE(d.organized());
    EXPECT_EQ(d.intensity()[1], 20);
    Eigen::Vector3f lo, hi;
    ASSERT_TRUE(d.Bounds(lo, hi));
    EXPECT_EQ(lo, Eigen::Vector3f(1, 1, 1));
    EXPECT_EQ(hi, Eigen::Vector3f(2, 2, 2));
    EXPECT_FALSE(PointCloud(2, 2).Bounds(lo, hi));
}

TEST(PointCloud, ResizeReusesCapacity) {
    PointCloud c(512, 424, PointCloud::ColorKind::kRgb);
    const float* x = c.x().data();
    c.Resize(256, 212, PointCloud::ColorKind::kRgb);
    EXPECT_EQ(c.x().data(), x);
    EXPECT_EQ(c.size(), 256u * 212u);
    EXPECT_ERROR_CONTAINS(c.Resize(-1, 2, PointCloud::ColorKind::kNone), "invalid cloud size");
}

}  // namespace
}  // namespace percept
