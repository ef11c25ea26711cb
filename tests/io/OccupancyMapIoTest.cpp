#include "percept/io/OccupancyMapIo.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

namespace percept::io {
namespace {

TEST(OccupancyMap, ReadsTheRealWillowGarageMap) {
    PERCEPT_REQUIRE_DATA(dir, "map_willow_turtlebot");
    const OccupancyGrid map = ReadOccupancyMap(dir / "willow-2010-02-18-0.10.yaml");
    EXPECT_EQ(map.width(), 566);
    EXPECT_EQ(map.height(), 608);
    EXPECT_DOUBLE_EQ(map.resolution_m(), 0.1);
    std::size_t occupied = 0, free = 0, unknown = 0;
    for (std::int8_t c : map.cells()) {
        occupied += c == 100;
        free += c == 0;
        unknown += c == -1;
    }
    EXPECT_EQ(occupied + free + unknown, map.cells().size());  // trinary
    // map_server's rule applied to the PGM's histogram independently (p = (255 - v) / 255,
    // p > 0.65 occupied, p < 0.196 free): the walls are mostly grey values that stay unknown.
    EXPECT_EQ(occupied, 544u);
    EXPECT_EQ(free, 109207u);
    EXPECT_EQ(unknown, 234377u);
    // A free cell's centre reads as free.
    for (int cy = 0; cy < map.height(); ++cy)
        for (int cx = 0; cx < map.width(); ++cx)
            if (map.at(cx, cy) == 0) {
                EXPECT_DOUBLE_EQ(*map.OccupancyAt(map.CellCenter(cx, cy)), 0.0);
                return;
            }
}

TEST(OccupancyMap, WriteThenReadRoundTripsTrinaryAndRaw) {
    test::TempDir dir;
    OccupancyGrid g(7, 5, 0.05, {-2.0, 1.5, 0.1});
    g.at(0, 0) = 100;
    g.at(6, 4) = 0;
    g.at(3, 2) = 0;
    WriteOccupancyMap(dir / "tri.yaml", g);
    EXPECT_EQ(ReadOccupancyMap(dir / "tri.yaml").cells(), g.cells());
    EXPECT_NE(test::ReadText(dir / "tri.yaml").find("mode: trinary"), std::string::npos);
    g.at(1, 1) = 42;  // intermediate occupancy needs raw mode to survive
    WriteOccupancyMap(dir / "raw.yaml", g);
    const OccupancyGrid back = ReadOccupancyMap(dir / "raw.yaml");
    EXPECT_EQ(back.cells(), g.cells());
    EXPECT_EQ(back.origin(), g.origin());
    EXPECT_DOUBLE_EQ(back.resolution_m(), 0.05);
}

TEST(OccupancyMap, BadInputIsAClearError) {
    test::TempDir dir;
    OccupancyGrid g(2, 2, 0.1, {0, 0, 0});
    WriteOccupancyMap(dir / "m.yaml", g);
    const std::string good = test::ReadText(dir / "m.yaml");
    auto with = [&](const std::string& from, const std::string& to) {
        std::string t = good;
        t.replace(t.find(from), from.size(), to);
        test::WriteText(dir / "bad.yaml", t);
        return dir / "bad.yaml";
    };
    EXPECT_ERROR_CONTAINS(ReadOccupancyMap(with("resolution: 0.1", "resolution: 0")),
                          "bad.yaml:2: resolution: must be a positive number");
    EXPECT_ERROR_CONTAINS(ReadOccupancyMap(with("resolution: 0.1", "resolution: -0.05")), "resolution");
    EXPECT_ERROR_CONTAINS(ReadOccupancyMap(with("origin: [0, 0, 0]", "origin: [0, 0]")), "expected 3 numbers, got 2");
    EXPECT_ERROR_CONTAINS(ReadOccupancyMap(with("free_thresh: 0.196", "free_thresh: 0.9")), "free_thresh < occupied_thresh");
    EXPECT_ERROR_CONTAINS(ReadOccupancyMap(with("image: m.pgm", "image: gone.pgm")), "gone.pgm: no such file");
    EXPECT_ERROR_CONTAINS(ReadOccupancyMap(with("mode: trinary", "mode: fuzzy")), "must be trinary, scale or raw");
    EXPECT_ERROR_CONTAINS(ReadOccupancyMap(with("negate: 0", "negate: 0\ncolour: red")), "unknown key 'colour'");
    test::WriteText(dir / "m.pgm", "P5\n2 2\n255\n");  // truncated pixels
    EXPECT_ERROR_CONTAINS(ReadOccupancyMap(dir / "m.yaml"), "cannot decode the image");
}

}  // namespace
}  // namespace percept::io
