#include "percept/io/ImageIo.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <limits>
#include <random>

namespace percept::io {
namespace {

TEST(ImageIo, Depth16RoundTripsBitExact) {
    test::TempDir dir;
    DepthImage d(64, 48);
    std::mt19937 rng(1);
    for (std::size_t i = 0; i < d.size(); ++i) d.data()[i] = static_cast<std::uint16_t>(rng());
    WriteImage16(dir / "d.png", d);
    EXPECT_EQ(ReadImage16(dir / "d.png", {64, 48}), d);
}

TEST(ImageIo, ColorRoundTripsAsRgb) {
    test::TempDir dir;
    ColorImage c(8, 4, 3);
    c(1, 2, 0) = 255;  // a red pixel
    c(3, 1, 2) = 200;  // a blue one
    WriteColor(dir / "c.png", c);
    const ColorImage back = ReadColor(dir / "c.png");
    EXPECT_EQ(back, c);
    WriteColor(dir / "c.jpg", c);
    EXPECT_EQ(ReadColor(dir / "c.jpg").width(), 8);
}

TEST(ImageIo, BadInputIsAClearError) {
    test::TempDir dir;
    EXPECT_ERROR_CONTAINS(ReadImage16(dir / "missing.png"), "missing.png: no such image file");
    ColorImage c(8, 4, 3);
    WriteColor(dir / "c.png", c);
    EXPECT_ERROR_CONTAINS(ReadImage16(dir / "c.png"),
                          "expected a single-channel 16-bit image, got 8-bit with 3 channel(s)");
    DepthImage d(8, 4);
    WriteImage16(dir / "d.png", d);
    EXPECT_ERROR_CONTAINS(ReadImage16(dir / "d.png", {512, 424}), "image is 8x4, expected 512x424");
    EXPECT_ERROR_CONTAINS(ReadColor(dir / "d.png"), "expected an 8-bit color image, got 16-bit");
    // Truncated file.
    const std::string bytes = test::ReadText(dir / "d.png");
    test::WriteText(dir / "t.png", bytes.substr(0, bytes.size() / 2));
    EXPECT_ERROR_CONTAINS(ReadImage16(dir / "t.png"), "t.png: cannot decode the image");
    test::WriteText(dir / "text.png", "not an image");
    EXPECT_ERROR_CONTAINS(ReadImage16(dir / "text.png"), "cannot decode");
    EXPECT_ERROR_CONTAINS(WriteImage16(dir / "nofolder" / "x.png", d), "cannot write the image");
    EXPECT_ERROR_CONTAINS(WriteImage16(dir / "e.png", DepthImage()), "must be non-empty");
}

TEST(ImageIo, SignedOrFloatDepthIsRejectedNotReinterpreted) {
    // Negative or NaN depth cannot hide in a 16-bit unsigned image: such files are refused.
    test::TempDir dir;
    cv::Mat s(4, 4, CV_16SC1, cv::Scalar(-100));
    ASSERT_TRUE(cv::imwrite((dir / "s.tiff").string(), s));
    EXPECT_ERROR_CONTAINS(ReadImage16(dir / "s.tiff"), "got 16-bit signed");
    cv::Mat f(4, 4, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    ASSERT_TRUE(cv::imwrite((dir / "f.tiff").string(), f));
    EXPECT_ERROR_CONTAINS(ReadImage16(dir / "f.tiff"), "got 32-bit float");
}

}  // namespace
}  // namespace percept::io
