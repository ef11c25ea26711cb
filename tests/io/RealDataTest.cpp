// The real 640x480 frame of PCL's grabber test sequence (a desk scene, no people, fx=fy=525):
// read it, make a recording of it and a cloud from it.
#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/PointCloudIo.hpp"
#include "percept/io/Recording.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

namespace percept::io {
namespace {

const std::string kStem = "frame_20121214T142255.814212";

PointCloud Unproject(const DepthImage& depth, const Intrinsics& k, double unit_m) {
    PointCloud cloud(depth.width(), depth.height());
    for (int y = 0; y < depth.height(); ++y) {
        for (int x = 0; x < depth.width(); ++x) {
            const std::uint16_t d = depth(x, y);
            if (d == 0) continue;
            cloud.SetPoint(static_cast<std::size_t>(y) * depth.width() + x,
                           k.Unproject({x, y}, d * unit_m).cast<float>());
        }
    }
    return cloud;
}

TEST(RealData, PclGrabberFrameBecomesARecordingAndACloud) {
    PERCEPT_REQUIRE_DATA(dir, "pcl_people");
    const auto seq = dir / "grabber_sequences";
    const DepthImage depth = ReadImage16(seq / (kStem + "_depth.tiff"), {640, 480});
    const ColorImage color = ReadColor(seq / (kStem + "_rgb.tiff"), {640, 480});
    // The derived lossless PNG is bit-identical to the TIFF.
    EXPECT_EQ(ReadImage16(dir / "derived" / ("grabber_" + kStem + "_depth_mm.png")), depth);

    std::uint16_t lo = 65535, hi = 0;
    std::size_t valid = 0;
    for (std::size_t i = 0; i < depth.size(); ++i) {
        const std::uint16_t d = depth.data()[i];
        if (d == 0) continue;
        ++valid;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
    }
    EXPECT_EQ(lo, 671);   // documented range in SOURCES.md: 671-1713 mm
    EXPECT_EQ(hi, 1713);
    EXPECT_GT(valid, depth.size() / 2);

    const Intrinsics k = ReadIntrinsics(seq / (kStem + ".xml"), {640, 480});
    EXPECT_DOUBLE_EQ(k.fx(), 525);
    EXPECT_DOUBLE_EQ(k.cy(), 240);

    test::TempDir tmp;
    NetworkInfo net;
    net.name = "pcl-grabber";
    CameraInfo cam;
    cam.id = "kinect";
    cam.sensor = "kinect1";
    cam.depth = k;
    cam.color = k;
    net.cameras = {cam};
    {
        RecordingWriter w(tmp / "rec", net);
        Frame f;
        f.camera_id = "kinect";
        f.stamp_ns = 1'355'494'975'814'212'000;
        f.depth = depth;
        f.color = color;
        w.Write(f);
    }
    RecordingReader r(tmp / "rec");
    const auto frame = r.Next();
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->depth, depth);
    EXPECT_EQ(frame->color, color);
    EXPECT_EQ(frame->stamp_ns, 1'355'494'975'814'212'000);
    EXPECT_FALSE(r.Next());

    const PointCloud cloud = Unproject(frame->depth, *frame->camera->depth, frame->camera->depth_unit_m);
    EXPECT_EQ(cloud.CountValid(), valid);
    Eigen::Vector3f bmin, bmax;
    ASSERT_TRUE(cloud.Bounds(bmin, bmax));
    EXPECT_NEAR(bmin.z(), 0.671f, 1e-6);
    EXPECT_NEAR(bmax.z(), 1.713f, 1e-6);
    // Within a 640x480 image at fx=525 the scene spans at most z * 320/525 sideways.
    EXPECT_LT(std::max(-bmin.x(), bmax.x()), 1.713f * 320.5f / 525.0f + 1e-3f);
    WritePcd(tmp / "cloud.pcd", cloud);
    const PointCloud back = ReadPcd(tmp / "cloud.pcd");
    EXPECT_EQ(back.width(), 640);
    EXPECT_EQ(back.height(), 480);
    EXPECT_EQ(back.CountValid(), valid);
}

TEST(RealData, UrfdDepthFramesReadAsSixteenBit) {
    PERCEPT_REQUIRE_DATA(dir, "urfd_fall01_depth");
    for (const char* n : {"fall-01-cam0-d-030.png", "fall-01-cam0-d-070.png",
                          "fall-01-cam0-d-090.png", "fall-01-cam0-d-099.png"}) {
        const DepthImage d = ReadImage16(dir / n);
        EXPECT_EQ(d.width(), 640) << n;
        EXPECT_EQ(d.height(), 480) << n;
        std::size_t nonzero = 0;
        for (std::size_t i = 0; i < d.size(); ++i) nonzero += d.data()[i] != 0;
        EXPECT_GT(nonzero, d.size() / 2) << n;
    }
}

}  // namespace
}  // namespace percept::io
