// The run's pictures: tiles, mosaics and the top view have the sizes they promise and draw
// what they are given.
#include "percept/pipeline/Pictures.hpp"

#include <gtest/gtest.h>

namespace percept::pipeline {
namespace {

int NonWhite(const ColorImage& im) {
    int n = 0;
    for (int y = 0; y < im.height(); ++y)
        for (int x = 0; x < im.width(); ++x) {
            const std::uint8_t* p = im.Row(y) + 3 * x;
            n += !(p[0] == 255 && p[1] == 255 && p[2] == 255);
        }
    return n;
}

TEST(Pictures, TilesMosaicsAndTheTopView) {
    Frame f;
    EXPECT_TRUE(Viewable(f).empty());
    f.depth = DepthImage(16, 12);
    EXPECT_EQ(Viewable(f).width(), 16);  // depth in false color when nothing else
    f.color = ColorImage(32, 24, 3);
    EXPECT_EQ(Viewable(f).width(), 32);  // color first

    const ColorImage tile = SnapshotTile(ColorImage(640, 480, 3), nullptr, Isometry3d::Identity(), {}, "cam0");
    EXPECT_EQ(tile.width(), 400);
    EXPECT_EQ(tile.height(), 300);
    const ColorImage placeholder = SnapshotTile({}, nullptr, Isometry3d::Identity(), {}, "cam1: no frame");
    EXPECT_EQ(placeholder.width(), 400);
    const ColorImage m = Mosaic({{tile, placeholder}, {tile}});
    EXPECT_EQ(m.width(), 800);
    EXPECT_EQ(m.height(), 600);  // rows as tall as their tallest tile
    EXPECT_TRUE(Mosaic({}).empty());

    NetworkInfo net;
    CameraInfo c;
    c.id = "cam0";
    c.T_world_cam.translation() = Eigen::Vector3d(0, 0, 2.5);
    net.cameras = {c};
    const ColorImage empty_view = TopView(net, {}, {});
    Paths tracks = {{1, {{1, 1}, {3, 2}, {4, 4}}}};
    const ColorImage view = TopView(net, tracks, {});
    EXPECT_LE(view.width(), 801);
    EXPECT_GT(view.width(), 100);
    EXPECT_GT(NonWhite(view), NonWhite(empty_view));  // the path is drawn
}

}  // namespace
}  // namespace percept::pipeline
