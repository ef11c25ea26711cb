// Several cameras' image folders and videos into one recording: frames, stamps, pixels and
// the network survive; wrong sizes, uneven streams and unknown cameras are errors.
#include "percept/io/ImageIo.hpp"
#include "percept/io/Import.hpp"
#include "percept/io/Recording.hpp"
#include "percept/core/Transform.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <fmt/format.h>

namespace percept::io {
namespace {

namespace fs = std::filesystem;

NetworkInfo Calibration() {
    NetworkInfo net;
    net.name = "lab";
    CameraInfo rgb;  // an RGB camera, as the calibration converters make them
    rgb.id = "rgb";
    rgb.has_depth = false;
    rgb.color = Intrinsics(64, 48, 60, 60, 31.5, 23.5);
    rgb.rate_hz = 10;
    CameraInfo rgbd;
    rgbd.id = "rgbd";
    rgbd.depth = Intrinsics(32, 24, 30, 30, 15.5, 11.5);
    rgbd.color = Intrinsics(64, 48, 60, 60, 31.5, 23.5);
    rgbd.T_world_cam = MakeTransform({1, 0, 2}, Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5));
    CameraInfo unused = rgb;
    unused.id = "unused";
    net.cameras = {rgb, rgbd, unused};
    return net;
}

ColorImage Solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    ColorImage img(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.Row(y)[3 * x] = r, img.Row(y)[3 * x + 1] = g, img.Row(y)[3 * x + 2] = b;
    return img;
}

struct Sources {
    test::TempDir dir;
    fs::path color_dir, video, depth_dir;
    Sources() {
        color_dir = dir / "rgb";
        depth_dir = dir / "rgbd_depth";
        fs::create_directories(color_dir);
        fs::create_directories(depth_dir);
        for (int i = 0; i < 3; ++i)
            WriteColor(color_dir / fmt::format("frame_{:03d}.png", i), Solid(64, 48, std::uint8_t(40 * i), 100, 200));
        test::WriteText(color_dir / "notes.txt", "not an image");  // ignored
        // Motion JPEG in AVI: written by OpenCV's own encoder, no external codec needed.
        video = dir / "rgbd.avi";
        cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, cv::Size(64, 48));
        EXPECT_TRUE(w.isOpened());
        for (int i = 0; i < 4; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 60 * i)));  // BGR: red grows
        w.release();
        for (int i = 0; i < 4; ++i) {
            DepthImage d(32, 24, 1, static_cast<std::uint16_t>(1000 + i));
            WriteImage16(depth_dir / fmt::format("{:03d}.png", i), d);
        }
    }
};

TEST(Import, FoldersAndAVideoBecomeOneRecording) {
    Sources s;
    CameraImportOptions o;
    o.first_stamp_ns = 5'000'000'000;
    const auto summary = ImportCameras(Calibration(), {{"rgb", s.color_dir, {}, {}}, {"rgbd", s.video, s.depth_dir, {}}},
                                       s.dir / "rec", o);
    ASSERT_EQ(summary.network.cameras.size(), 2u);
    EXPECT_EQ(summary.frames, (std::vector<std::size_t>{3, 4}));
    EXPECT_EQ(summary.not_imported, (std::vector<std::string>{"unused"}));

    RecordingReader reader(s.dir / "rec");
    EXPECT_FALSE(reader.network().cameras[0].has_depth);
    EXPECT_TRUE(reader.network().cameras[1].has_depth);
    EXPECT_TRUE(reader.network().cameras[1].T_world_cam.isApprox(Calibration().cameras[1].T_world_cam));
    std::map<std::string, std::vector<Frame>> got;
    while (auto f = reader.Next()) got[f->camera_id].push_back(std::move(*f));
    ASSERT_EQ(got["rgb"].size(), 3u);
    ASSERT_EQ(got["rgbd"].size(), 4u);
    EXPECT_EQ(got["rgb"][2].stamp_ns, 5'000'000'000 + 200'000'000);   // 10 Hz from the network
    EXPECT_EQ(got["rgbd"][1].stamp_ns, 5'000'000'000 + 33'333'333);   // 30 Hz default
    EXPECT_EQ(got["rgb"][2].color.Row(10)[3 * 5], 80);                 // PNG: exact
    EXPECT_EQ(got["rgbd"][3].depth.Row(3)[4], 1003);
    EXPECT_NEAR(got["rgbd"][3].color.Row(20)[3 * 30], 180, 6);         // JPEG: close, and RGB order
    EXPECT_LT(got["rgbd"][3].color.Row(20)[3 * 30 + 2], 8);

    // A rate for all cameras, and a frame limit.
    o.rate_hz = 20;
    o.max_frames = 2;
    o.writer.overwrite = true;
    const auto limited = ImportCameras(Calibration(), {{"rgb", s.color_dir, {}, {}}}, s.dir / "rec", o);
    EXPECT_EQ(limited.frames, (std::vector<std::size_t>{2}));
    RecordingReader again(s.dir / "rec");
    EXPECT_EQ(again.Index("rgb").back().stamp_ns, 5'000'000'000 + 50'000'000);
}

TEST(Import, BadInputNamesTheCameraAndFile) {
    Sources s;
    const NetworkInfo net = Calibration();
    EXPECT_ERROR_CONTAINS(ImportCameras(net, {{"nope", s.color_dir, {}, {}}}, s.dir / "r1"), "'nope' is not in the calibration");
    EXPECT_ERROR_CONTAINS(ImportCameras(net, {{"rgb", s.color_dir, {}, {}}, {"rgb", s.color_dir, {}, {}}}, s.dir / "r2"),
                          "twice");
    EXPECT_ERROR_CONTAINS(ImportCameras(net, {{"rgb", {}, s.depth_dir, {}}}, s.dir / "r3"), "no depth intrinsics");
    // 3 color images against 4 depth images.
    EXPECT_ERROR_CONTAINS(ImportCameras(net, {{"rgbd", s.color_dir, s.depth_dir, {}}}, s.dir / "r4"),
                          "3 color images but 4 depth images");
    // An image of the wrong size names the file.
    WriteColor(s.color_dir / "frame_001.png", Solid(32, 24, 0, 0, 0));
    EXPECT_ERROR_CONTAINS(ImportCameras(net, {{"rgb", s.color_dir, {}, {}}}, s.dir / "r5"), "frame_001.png");
    // A truncated image.
    test::WriteText(s.color_dir / "frame_001.png", "\x89PNG\r\n");
    EXPECT_ERROR_CONTAINS(ImportCameras(net, {{"rgb", s.color_dir, {}, {}}}, s.dir / "r6"), "frame_001.png");
    // Not a video.
    test::WriteText(s.dir / "fake.mp4", "nothing");
    EXPECT_ERROR_CONTAINS(ImportCameras(net, {{"rgb", s.dir / "fake.mp4", {}, {}}}, s.dir / "r7"), "fake.mp4");
    EXPECT_ERROR_CONTAINS(ImportCameras(net, {{"rgb", s.dir / "missing", {}, {}}}, s.dir / "r8"), "no such folder or video");
    // Stamps that leave the int64 nanosecond range are refused (they wrapped around before).
    CameraImportOptions late;
    late.first_stamp_ns = 9'223'372'036'000'000'000;
    late.rate_hz = 1;
    EXPECT_ERROR_CONTAINS(ImportCameras(net, {{"rgbd", s.video, s.depth_dir, {}}}, s.dir / "r10", late),
                          "outside the 64-bit nanosecond range");
    CameraImportOptions bad;
    bad.rate_hz = -1;
    EXPECT_ERROR_CONTAINS(ImportCameras(net, {{"rgb", s.color_dir, {}, {}}}, s.dir / "r9", bad), "frame rate");
}

}  // namespace
}  // namespace percept::io

namespace percept::io {
namespace {

TEST(StampFile, TimesInEachUnitCommentsAndExactIntegers) {
    test::TempDir dir;
    test::WriteText(dir / "s.txt", "# capture times\n1.5\n\n  2.25  \n3\n");
    EXPECT_EQ(ReadStampFile(dir / "s.txt", StampUnit::kSeconds),
              (std::vector<Stamp>{1'500'000'000, 2'250'000'000, 3'000'000'000}));
    test::WriteText(dir / "ns.txt", "1700000000123456789\n1700000000156789012\n");  // exact beyond double's 53 bits
    EXPECT_EQ(ReadStampFile(dir / "ns.txt", StampUnit::kNanoseconds),
              (std::vector<Stamp>{1700000000123456789, 1700000000156789012}));
    test::WriteText(dir / "ms.txt", "10\n43.5\n");
    EXPECT_EQ(ReadStampFile(dir / "ms.txt", StampUnit::kMilliseconds), (std::vector<Stamp>{10'000'000, 43'500'000}));
    StampUnit u{};
    EXPECT_TRUE(ParseStampUnit("us", u));
    EXPECT_EQ(u, StampUnit::kMicroseconds);
    EXPECT_FALSE(ParseStampUnit("min", u));
}

TEST(StampFile, BadTimesNameTheFileAndLine) {
    test::TempDir dir;
    test::WriteText(dir / "a.txt", "1\n2\n2\n");
    EXPECT_ERROR_CONTAINS(ReadStampFile(dir / "a.txt", StampUnit::kSeconds), "a.txt:3: 2 is not later");
    test::WriteText(dir / "b.txt", "1\nabc\n");
    EXPECT_ERROR_CONTAINS(ReadStampFile(dir / "b.txt", StampUnit::kSeconds), "b.txt:2: 'abc' is not a time");
    test::WriteText(dir / "c.txt", "nan\n");
    EXPECT_ERROR_CONTAINS(ReadStampFile(dir / "c.txt", StampUnit::kSeconds), "is not a time");
    test::WriteText(dir / "d.txt", "10000000000\n");  // 1e10 s: past 2^63 ns
    EXPECT_ERROR_CONTAINS(ReadStampFile(dir / "d.txt", StampUnit::kSeconds), "outside the 64-bit nanosecond range");
    EXPECT_ERROR_CONTAINS(ReadStampFile(dir / "none.txt", StampUnit::kSeconds), "cannot read the stamp file");
}

TEST(Import, StampFilesGiveEachFrameItsCaptureTime) {
    Sources s;
    test::WriteText(s.dir / "rgb.txt", "0.0\n0.031\n0.1\n");  // uneven: a dropped frame after the second
    CameraImportOptions o;
    o.first_stamp_ns = 1'000'000'000;
    ImportCameras(Calibration(), {{"rgb", s.color_dir, {}, s.dir / "rgb.txt"}}, s.dir / "rec", o);
    RecordingReader reader(s.dir / "rec");
    const auto& index = reader.Index("rgb");
    ASSERT_EQ(index.size(), 3u);
    EXPECT_EQ(index[1].stamp_ns, 1'031'000'000);
    EXPECT_EQ(index[2].stamp_ns, 1'100'000'000);
    // A stamp file that does not match the frames is an error, either way.
    test::WriteText(s.dir / "short.txt", "0\n1\n");
    EXPECT_ERROR_CONTAINS(ImportCameras(Calibration(), {{"rgb", s.color_dir, {}, s.dir / "short.txt"}}, s.dir / "r2"),
                          "has 2 times, but frame 2 exists");
    test::WriteText(s.dir / "long.txt", "0\n1\n2\n3\n");
    EXPECT_ERROR_CONTAINS(ImportCameras(Calibration(), {{"rgb", s.color_dir, {}, s.dir / "long.txt"}}, s.dir / "r3"),
                          "has 4 times for 3 frames");
}

}  // namespace
}  // namespace percept::io
