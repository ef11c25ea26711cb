#include "percept/io/ImageIo.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <fstream>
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

// PNG and JPEG are decoded by libpng and libjpeg directly: the same pixels as OpenCV's
// decoders, and their complaints in percept's message, not on stderr.
TEST(ImageIo, PngAndJpegDecodeAsOpenCvDoesAndTheirErrorsStayInTheMessage) {
    test::TempDir dir;
    cv::Mat bgr(37, 53, CV_8UC3), bgra(37, 53, CV_8UC4), gray(37, 53, CV_8UC1), gray16(37, 53, CV_16UC1);
    cv::randu(bgr, 0, 256);
    cv::randu(bgra, 0, 256);
    cv::randu(gray, 0, 256);
    cv::randu(gray16, 0, 65536);
    const std::pair<const char*, const cv::Mat*> files[] = {{"bgr.png", &bgr},  {"bgra.png", &bgra}, {"gray.png", &gray},
                                                            {"g16.png", &gray16}, {"bgr.jpg", &bgr},  {"gray.jpg", &gray}};
    for (const auto& [name, m] : files) ASSERT_TRUE(cv::imwrite((dir / name).string(), *m));
    // A palette PNG at 2 bits a pixel (OpenCV cannot write one): 2x2, red, green / blue, white.
    const unsigned char palette_png[] = {
        0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
        0x00, 0x02, 0x00, 0x00, 0x00, 0x02, 0x02, 0x03, 0x00, 0x00, 0x00, 0x0f, 0xd8, 0xe5, 0xb7, 0x00, 0x00, 0x00,
        0x0c, 0x50, 0x4c, 0x54, 0x45, 0xff, 0x00, 0x00, 0x00, 0xff, 0x00, 0x00, 0x00, 0xff, 0xff, 0xff, 0xff, 0xfb,
        0x00, 0x60, 0xf6, 0x00, 0x00, 0x00, 0x0c, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0x10, 0x60, 0xd8, 0x00,
        0x00, 0x00, 0xe4, 0x00, 0xc1, 0x27, 0xa8, 0xe8, 0x57, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae,
        0x42, 0x60, 0x82};
    {
        std::ofstream out(dir / "palette.png", std::ios::binary);
        out.write(reinterpret_cast<const char*>(palette_png), sizeof palette_png);
    }
    const char* color_files[] = {"bgr.png", "bgra.png", "gray.png", "bgr.jpg", "gray.jpg", "palette.png"};
    for (const char* name : color_files) {
        const cv::Mat cv_m = cv::imread((dir / name).string(), cv::IMREAD_UNCHANGED);
        ASSERT_FALSE(cv_m.empty()) << name;
        cv::Mat rgb;
        cv::cvtColor(cv_m, rgb, cv_m.channels() == 1 ? cv::COLOR_GRAY2RGB
                                : cv_m.channels() == 3 ? cv::COLOR_BGR2RGB : cv::COLOR_BGRA2RGB);
        const ColorImage mine = ReadColor(dir / name);
        ASSERT_EQ(mine.width(), rgb.cols) << name;
        ASSERT_EQ(mine.height(), rgb.rows) << name;
        EXPECT_EQ(std::memcmp(mine.data(), rgb.data, mine.size()), 0) << name << ": other pixels than OpenCV's";
    }
    const auto p = ReadColor(dir / "palette.png");
    EXPECT_EQ(p(0, 0, 0), 255);  // red
    EXPECT_EQ(p(0, 0, 1), 0);
    EXPECT_EQ(p(1, 0, 1), 255);  // green
    EXPECT_EQ(p(0, 1, 2), 255);  // blue
    EXPECT_EQ(p(0, 1, 0), 0);
    EXPECT_EQ(p(1, 1, 0), 255);  // white
    const auto g16 = ReadImage16(dir / "g16.png");
    EXPECT_EQ(std::memcmp(g16.data(), gray16.data, g16.size() * 2), 0);
    EXPECT_EQ(std::memcmp(ReadImage8(dir / "gray.png").data(), gray.data, gray.total()), 0);
    // Truncated: one percept error each, nothing printed by the decoders.
    for (const char* name : {"bgr.png", "bgr.jpg"}) {
        const std::string bytes = test::ReadText(dir / name);
        const std::filesystem::path cut = dir / (std::string("cut-") + name);
        test::WriteText(cut, bytes.substr(0, bytes.size() * 2 / 3));
        testing::internal::CaptureStderr();
        EXPECT_ERROR_CONTAINS(ReadColor(cut), "is corrupt or truncated");
        EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << name;
    }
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
