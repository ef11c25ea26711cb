#include "percept/io/PointCloudIo.hpp"

#include "TestSupport.hpp"

#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"

#include <sys/stat.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace percept::io {
namespace {

PointCloud RandomCloud(int w, int h, PointCloud::ColorKind kind, std::mt19937& rng) {
    PointCloud c(w, h, kind);
    std::uniform_real_distribution<float> u(-5, 5);
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (i % 7 == 3) continue;  // leave some NaN points
        c.SetPoint(i, {u(rng), u(rng), u(rng)});
        if (kind == PointCloud::ColorKind::kIntensity) c.intensity()[i] = u(rng) + 5;
        if (kind == PointCloud::ColorKind::kRgb) {
            for (int k = 0; k < 3; ++k) c.rgb()[3 * i + k] = static_cast<std::uint8_t>(rng());
        }
    }
    return c;
}

void ExpectSameCloud(const PointCloud& a, const PointCloud& b) {
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.width(), b.width());
    EXPECT_EQ(a.height(), b.height());
    ASSERT_EQ(a.color_kind(), b.color_kind());
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.IsValid(i), b.IsValid(i)) << i;
        if (a.IsValid(i)) {
            ASSERT_EQ(a.Point(i), b.Point(i)) << i;
        }
    }
    EXPECT_TRUE(std::equal(a.rgb().begin(), a.rgb().end(), b.rgb().begin(), b.rgb().end()));
    EXPECT_TRUE(std::equal(a.intensity().begin(), a.intensity().end(), b.intensity().begin(),
                           b.intensity().end()));
}

class PcdRoundTrip : public ::testing::TestWithParam<std::tuple<PointCloud::ColorKind, CloudEncoding>> {};

TEST_P(PcdRoundTrip, IsExactAndKeepsOrganization) {
    const auto [kind, encoding] = GetParam();
    std::mt19937 rng(21);
    test::TempDir dir;
    const PointCloud c = RandomCloud(13, 7, kind, rng);
    WritePcd(dir / "c.pcd", c, encoding);
    ExpectSameCloud(c, ReadPcd(dir / "c.pcd"));
}

INSTANTIATE_TEST_SUITE_P(AllKinds, PcdRoundTrip,
                         ::testing::Combine(::testing::Values(PointCloud::ColorKind::kNone,
                                                              PointCloud::ColorKind::kIntensity,
                                                              PointCloud::ColorKind::kRgb),
                                            ::testing::Values(CloudEncoding::kBinary,
                                                              CloudEncoding::kAscii)));

TEST(Ply, RoundTripKeepsValidPointsAndColors) {
    std::mt19937 rng(22);
    test::TempDir dir;
    for (auto kind : {PointCloud::ColorKind::kNone, PointCloud::ColorKind::kIntensity,
                      PointCloud::ColorKind::kRgb}) {
        for (auto enc : {CloudEncoding::kBinary, CloudEncoding::kAscii}) {
            const PointCloud c = RandomCloud(10, 3, kind, rng);
            WritePly(dir / "c.ply", c, enc);
            ExpectSameCloud(c.Compacted(), ReadPly(dir / "c.ply"));
        }
    }
}

TEST(Ply, ReadsBigEndianWithFacesAndFloatColors) {
    test::TempDir dir;
    std::string text =
        "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
        "property double z\nproperty float red\nproperty float green\nproperty float blue\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    auto put_be = [&](const void* v, int n) {
        const char* p = static_cast<const char*>(v);
        for (int i = n - 1; i >= 0; --i) text.push_back(p[i]);
    };
    for (double x : {1.0, 2.0, 3.0}) put_be(&x, 8);
    for (float c : {1.0f, 0.5f, 0.0f}) put_be(&c, 4);
    for (double x : {-1.0, -2.0, -3.0}) put_be(&x, 8);
    for (float c : {0.0f, 0.0f, 1.0f}) put_be(&c, 4);
    text.push_back(3);
    for (int i : {0, 1, 0}) put_be(&i, 4);
    test::WriteText(dir / "be.ply", text);
    const PointCloud c = ReadPly(dir / "be.ply");
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c.Point(1), Eigen::Vector3f(-1, -2, -3));
    EXPECT_EQ(c.rgb()[0], 255);
    EXPECT_EQ(c.rgb()[1], 127);
    EXPECT_EQ(c.rgb()[5], 255);
}

TEST(Pcd, ReadsTheRealKinect2Clusters) {
    PERCEPT_REQUIRE_DATA(dir, "fallen_person_pcd");
    for (const char* name : {"fallen_person_0000.pcd", "fallen_person_0003.pcd",
                             "fallen_person_0113.pcd", "fallen_person_0216.pcd"}) {
        const PointCloud c = ReadPcd(dir / name);
        EXPECT_GE(c.size(), 2300u) << name;
        EXPECT_LE(c.size(), 3300u) << name;
        EXPECT_EQ(c.CountValid(), c.size()) << name;
        Eigen::Vector3f lo, hi;
        ASSERT_TRUE(c.Bounds(lo, hi));
        // A lying person: about 1-2 m long, in front of the camera (metres, optical frame).
        const Eigen::Vector3f extent = hi - lo;
        EXPECT_GT(extent.maxCoeff(), 0.8f) << name;
        EXPECT_LT(extent.maxCoeff(), 2.5f) << name;
        EXPECT_GT(lo.z(), 0.3f) << name;
        EXPECT_LT(hi.z(), 8.0f) << name;
    }
}

TEST(Pcd, BadInputIsAClearError) {
    test::TempDir dir;
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "none.pcd"), "no such cloud file");
    // A FIFO (a reader would block on it for ever) and a folder are refused before opening.
    ASSERT_EQ(::mkfifo((dir / "fifo.pcd").c_str(), 0600), 0);
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "fifo.pcd"), "not a regular file");
    EXPECT_ERROR_CONTAINS(ReadPly(dir / "fifo.pcd"), "not a regular file");
    EXPECT_ERROR_CONTAINS(ReadColor(dir / "fifo.pcd"), "not a regular file");
    EXPECT_ERROR_CONTAINS(ReadNetworkYaml(dir / "fifo.pcd"), "not a regular file");
    EXPECT_ERROR_CONTAINS(ReadPcd(dir.path()), "not a regular file");
    test::WriteText(dir / "a.pcd", "hello world\n");
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "a.pcd"), "unexpected PCD header line 'hello world'");
    const std::string header =
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\n";
    test::WriteText(dir / "t.pcd", header + "DATA ascii\n1 2 3\n4 5 6\n");
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "t.pcd"), "truncated");
    test::WriteText(dir / "b.pcd", header + "DATA binary\n" + std::string(20, '\0'));
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "b.pcd"), "truncated: 3 points of 12 bytes need 36 bytes");
    test::WriteText(dir / "n.pcd", header + "DATA ascii\n1 2 3\n4 five 6\n7 8 9\n");
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "n.pcd"), "'five' is not a number");
    test::WriteText(dir / "p.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 4\nDATA ascii\n");
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "p.pcd"), "POINTS 4 differs from WIDTH x HEIGHT = 3");
    test::WriteText(dir / "xy.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2\n");
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "xy.pcd"), "no x, y and z fields");
    test::WriteText(dir / "big.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4000000000\nHEIGHT 4000000000\nDATA binary\n");
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "big.pcd"), "implausibly large");
    test::WriteText(dir / "c.pcd", header + "DATA binary_compressed\n" + std::string("\x05\0\0\0\x24\0\0\0garbage", 15));
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "c.pcd"), "corrupt compressed data");
    test::WriteText(dir / "ty.pcd", "FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "ty.pcd"), "unsupported TYPE F SIZE 3");
    // Found by fuzz_pcd: a COUNT beyond int wrapped, and an empty ascii cloud still allocated one
    // string per declared token (59 GB here); the input is kept in fuzz/corpus/pcd/.
    test::WriteText(dir / "count.pcd", "FIELDS x y z i\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 666666666666661 1 1\n"
                                       "WIDTH 4\nHEIGHT 0\nDATA ascii\n");
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "count.pcd"), "field 'y' has SIZE 4 COUNT 666666666666661: percept reads at most");
    test::WriteText(dir / "size.pcd", "FIELDS x y z\nSIZE 4 4 4294967300\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
    EXPECT_ERROR_CONTAINS(ReadPcd(dir / "size.pcd"), "SIZE 4294967300");
    test::WriteText(dir / "empty.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 60000 1\nWIDTH 0\nHEIGHT 1\nDATA ascii\n");
    EXPECT_EQ(ReadPcd(dir / "empty.pcd").size(), 0u);
    EXPECT_ERROR_CONTAINS(ReadCloud(dir / "x.obj"), "unknown cloud format '.obj'");
}

TEST(Ply, BadInputIsAClearError) {
    test::TempDir dir;
    test::WriteText(dir / "a.ply", "plx\n");
    EXPECT_ERROR_CONTAINS(ReadPly(dir / "a.ply"), "not a PLY file");
    // An element of 1e18 items without properties (it looped for ever), and one that claims
    // more items than there are bytes, before the vertices.
    test::WriteText(dir / "e.ply", "ply\nformat binary_little_endian 1.0\nelement junk 1000000000000000000\n"
                                   "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n" +
                                       std::string(12, '\0'));
    EXPECT_ERROR_CONTAINS(ReadPly(dir / "e.ply"), "no properties");
    test::WriteText(dir / "f.ply", "ply\nformat binary_little_endian 1.0\nelement junk 1000000000000000000\n"
                                   "property uchar a\nelement vertex 1\nproperty float x\nproperty float y\n"
                                   "property float z\nend_header\n" + std::string(12, '\0'));
    EXPECT_ERROR_CONTAINS(ReadPly(dir / "f.ply"), "truncated: element 'junk'");
    test::WriteText(dir / "b.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n");
    EXPECT_ERROR_CONTAINS(ReadPly(dir / "b.ply"), "truncated");
    test::WriteText(dir / "c.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n" + std::string(13, '\0'));
    EXPECT_ERROR_CONTAINS(ReadPly(dir / "c.ply"), "truncated: element 'vertex' ends at item 1 of 2");
    test::WriteText(dir / "d.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\nend_header\n");
    EXPECT_ERROR_CONTAINS(ReadPly(dir / "d.ply"), "unknown property type 'quaternion'");
    test::WriteText(dir / "e.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n");
    EXPECT_ERROR_CONTAINS(ReadPly(dir / "e.ply"), "incomplete PLY header");
}

}  // namespace
}  // namespace percept::io
