// The resource limits (core/Limits.hpp): small hostile files that declare huge contents are
// refused from their headers, before anything large is allocated.
#include "percept/core/Intrinsics.hpp"
#include "percept/core/Limits.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/PointCloudIo.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace percept::test {
namespace {

std::string PcdHeader(const std::string& count, int w, int h, const std::string& data) {
    return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT " + count + "\nWIDTH " + std::to_string(w) +
           "\nHEIGHT " + std::to_string(h) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(std::int64_t{w} * h) +
           "\nDATA " + data + "\n";
}

TEST(Limits, PcdHeadersDeclaringHugeCloudsAreRefused) {
    TempDir dir;
    // 13000 x 13000 points: over the cloud limit.
    WriteText(dir / "big.pcd", PcdHeader("1 1 1", 13000, 13000, "binary_compressed") + std::string(18, '\0'));
    EXPECT_ERROR_CONTAINS(io::ReadCloud(dir / "big.pcd"), "more than percept reads");
    // 2000 x 2000 compressed into 10 bytes: impossible for LZF, refused before the 48 MB buffer.
    std::string c = PcdHeader("1 1 1", 2000, 2000, "binary_compressed");
    const std::uint32_t sizes[2] = {10, 2000u * 2000u * 12u};
    c.append(reinterpret_cast<const char*>(sizes), 8);
    c += "abcdefghij";
    WriteText(dir / "lzf.pcd", c);
    EXPECT_ERROR_CONTAINS(io::ReadCloud(dir / "lzf.pcd"), "cannot expand");
    // COUNT 100000000 per point in ASCII: 3 GB of tokens before; now beyond the field limit, and
    // a COUNT within it that the data cannot hold is "truncated" before any token is allocated.
    WriteText(dir / "count.pcd", PcdHeader("1 1 100000000", 1, 1, "ascii") + "1 2 3\n");
    EXPECT_ERROR_CONTAINS(io::ReadCloud(dir / "count.pcd"), "COUNT 100000000: percept reads at most");
    WriteText(dir / "tokens.pcd", PcdHeader("1 1 60000", 1, 1, "ascii") + "1 2 3\n");
    EXPECT_ERROR_CONTAINS(io::ReadCloud(dir / "tokens.pcd"), "truncated");
    // An ascii payload under DATA binary (it was read as floats), and a binary file with a
    // trailing newline (tolerated).
    WriteText(dir / "mixed.pcd", PcdHeader("1 1 1", 1, 1, "binary") + "1.0 2.0 3.0\n4.0 5.0 6.0\n");
    EXPECT_ERROR_CONTAINS(io::ReadCloud(dir / "mixed.pcd"), "an ascii payload?");
    const float xyz[3] = {1, 2, 3};
    WriteText(dir / "nl.pcd", PcdHeader("1 1 1", 1, 1, "binary") + std::string(reinterpret_cast<const char*>(xyz), 12) + "\n");
    EXPECT_EQ(io::ReadCloud(dir / "nl.pcd").x()[0], 1.0f);
}

// A 1 KB PNG whose header says 23170 x 23170 x 16 bit (1 GB decoded): refused from its IHDR.
TEST(Limits, PngBombIsRefusedFromItsHeader) {
    TempDir dir;
    std::string png = "\x89PNG\r\n\x1a\n";
    const unsigned char ihdr[] = {0, 0, 0, 13, 'I', 'H', 'D', 'R', 0, 0, 0x5a, 0x82, 0, 0, 0x5a, 0x82, 16, 0, 0, 0, 0,
                                  0, 0, 0, 0};
    png.append(reinterpret_cast<const char*>(ihdr), sizeof ihdr);
    png += std::string(1000, '\0');
    WriteText(dir / "bomb.png", png);
    EXPECT_ERROR_CONTAINS(io::ReadImage16(dir / "bomb.png"), "23170x23170, larger than percept reads");
    EXPECT_ERROR_CONTAINS(io::ReadColor(dir / "bomb.png"), "larger than percept reads");
    // A real PNG of the wrong size is refused before it is decoded, naming both sizes.
    io::WriteImage16(dir / "small.png", DepthImage(4, 3));
    EXPECT_ERROR_CONTAINS(io::ReadImage16(dir / "small.png", {8, 6}), "image is 4x3, expected 8x6");
    EXPECT_EQ(io::ReadImage16(dir / "small.png", {4, 3}).width(), 4);
}

TEST(Limits, IntrinsicsOfAbsurdImageSizesAreRefused) {
    EXPECT_ERROR_CONTAINS(Intrinsics(70000, 10, 500, 500, 10, 5), "larger than percept handles");
    EXPECT_ERROR_CONTAINS(Intrinsics(20000, 20000, 500, 500, 10, 5), "larger than percept handles");
    EXPECT_NO_THROW(Intrinsics(7680, 4320, 5000, 5000, 3839.5, 2159.5));  // 8K
}

}  // namespace
}  // namespace percept::test
