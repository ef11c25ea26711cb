#include "percept/core/Image.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

namespace percept {
namespace {

TEST(Image, ConstructsFilledAndIndexesRowMajorInterleaved) {
    ColorImage img(4, 3, 3, 7);
    EXPECT_EQ(img.size(), 4u * 3u * 3u);
    EXPECT_EQ(img.SizeBytes(), 36u);
    EXPECT_EQ(img(3, 2, 2), 7);
    img(1, 2, 0) = 9;
    EXPECT_EQ(img.data()[(2 * 4 + 1) * 3], 9);
    EXPECT_EQ(img.Row(2)[3], 9);
}

TEST(Image, ResizeKeepsAllocationWhenShrinking) {
    DepthImage img(100, 100);
    const auto* before = img.data();
    img.Resize(50, 50);
    EXPECT_EQ(img.data(), before);
    EXPECT_EQ(img.width(), 50);
    EXPECT_EQ(img.size(), 2500u);
}

TEST(Image, CheckedAccessThrowsOutside) {
    DepthImage img(2, 2, 1, 5);
    EXPECT_EQ(img.At(1, 1), 5);
    EXPECT_ERROR_CONTAINS(img.At(2, 0), "outside a 2x2x1 image");
    EXPECT_ERROR_CONTAINS(img.At(0, -1), "outside");
}

TEST(Image, RejectsNegativeSizes) {
    EXPECT_ERROR_CONTAINS(DepthImage(-1, 3), "invalid image size");
    EXPECT_ERROR_CONTAINS(ColorImage(3, 3, 0), "invalid image size");
}

TEST(ImageView, StridedViewAddressesSubImage) {
    DepthImage img(6, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 6; ++x) img(x, y) = static_cast<std::uint16_t>(10 * y + x);
    // A 2x2 window at (3, 1) over the image's memory.
    ImageView<const std::uint16_t> win(&img(3, 1), 2, 2, 1, img.width());
    EXPECT_EQ(win(0, 0), 13);
    EXPECT_EQ(win(1, 1), 24);
    EXPECT_TRUE(win.Contains(1, 1));
    EXPECT_FALSE(win.Contains(2, 0));
    const ImageView<const std::uint16_t> cview = img.View();
    EXPECT_EQ(cview(5, 3), 35);
}

TEST(ImageView, RejectsShortStride) {
    std::uint16_t data[8] = {};
    EXPECT_ERROR_CONTAINS(ImageView<std::uint16_t>(data, 4, 2, 1, 3), "row stride 3");
    EXPECT_ERROR_CONTAINS(ImageView<std::uint16_t>(nullptr, 4, 2), "null data");
}

}  // namespace
}  // namespace percept
