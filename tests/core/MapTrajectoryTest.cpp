#include "percept/core/OccupancyGrid.hpp"
#include "percept/core/Trajectory.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

namespace percept {
namespace {

TEST(OccupancyGrid, WorldToCellAndBack) {
    OccupancyGrid g(10, 5, 0.1, {1.0, 2.0, 0.0});
    EXPECT_EQ(g.WorldToCell({1.05, 2.05}), Eigen::Vector2i(0, 0));
    EXPECT_EQ(g.WorldToCell({1.95, 2.45}), Eigen::Vector2i(9, 4));
    EXPECT_FALSE(g.WorldToCell({0.99, 2.1}).has_value());
    EXPECT_FALSE(g.WorldToCell({2.0, 2.1}).has_value());
    EXPECT_FALSE(g.WorldToCell({NAN, 2.1}).has_value());
    for (int cx = 0; cx < 10; ++cx)
        for (int cy = 0; cy < 5; ++cy) EXPECT_EQ(g.WorldToCell(g.CellCenter(cx, cy)), Eigen::Vector2i(cx, cy));
}

TEST(OccupancyGrid, RotatedOriginRoundTrips) {
    OccupancyGrid g(20, 20, 0.05, {-1.0, 0.5, 0.7});
    for (int cx = 0; cx < 20; cx += 3)
        for (int cy = 0; cy < 20; cy += 3) EXPECT_EQ(g.WorldToCell(g.CellCenter(cx, cy)), Eigen::Vector2i(cx, cy));
}

TEST(OccupancyGrid, OccupancyUnknownAndOutside) {
    OccupancyGrid g(2, 2, 1.0, {0, 0, 0});
    g.at(0, 0) = 100;
    g.at(1, 0) = 0;
    EXPECT_DOUBLE_EQ(*g.OccupancyAt({0.5, 0.5}), 1.0);
    EXPECT_DOUBLE_EQ(*g.OccupancyAt({1.5, 0.5}), 0.0);
    EXPECT_FALSE(g.OccupancyAt({0.5, 1.5}).has_value());  // unknown
    EXPECT_FALSE(g.OccupancyAt({5, 5}).has_value());      // outside
}

TEST(OccupancyGrid, RejectsBadGeometry) {
    EXPECT_ERROR_CONTAINS(OccupancyGrid(0, 2, 0.1, {0, 0, 0}), "size must be positive");
    EXPECT_ERROR_CONTAINS(OccupancyGrid(2, 2, 0.0, {0, 0, 0}), "resolution");
    EXPECT_ERROR_CONTAINS(OccupancyGrid(2, 2, 0.1, {NAN, 0, 0}), "origin");
}

TEST(Trajectory, InterpolatesAndBoundsExtrapolation) {
    Trajectory t;
    t.Append(1'000, PlanarPose(0, 0, 0));
    t.Append(3'000, PlanarPose(2, 0, 1.0));
    const auto mid = t.At(2'000);
    ASSERT_TRUE(mid.has_value());
    EXPECT_NEAR(mid->translation().x(), 1.0, 1e-12);
    EXPECT_NEAR(RotationDistance(*mid, PlanarPose(0, 0, 0)), 0.5, 1e-9);
    EXPECT_FALSE(t.At(500).has_value());
    EXPECT_TRUE(t.At(500, 600).has_value());
    EXPECT_FALSE(t.At(3'500, 100).has_value());
    EXPECT_ERROR_CONTAINS(t.Append(3'000, PlanarPose(0, 0, 0)), "must increase");
    EXPECT_FALSE(Trajectory().At(0).has_value());
}

}  // namespace
}  // namespace percept
