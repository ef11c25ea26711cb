// percept recording import --rosbag on bags written here with Debian's rosbag library: two
// cameras (one with 16-bit depth and BGR color on separate optical frames joined by
// /tf_static, one with float depth in metres and NaN holes, posed by /tf), their camera_info;
// and the bags it must refuse with a clear message.
#include "TestSupport.hpp"

#include "percept/core/Transform.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/Recording.hpp"
#include "percept/io/RosbagImport.hpp"

#include "RosbagTestBags.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

namespace percept::test {
namespace {

const Isometry3d kWorldBase = MakeTransform(Eigen::Vector3d(1, 2, 0.5), Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())));
const Isometry3d kBaseDepth = MakeTransform(Eigen::Vector3d(0, 0, 1.5), Eigen::Quaterniond(Eigen::AngleAxisd(-1.9, Eigen::Vector3d::UnitX())));
const Isometry3d kDepthColor = MakeTransform(Eigen::Vector3d(0.052, 0, 0), Eigen::Quaterniond::Identity());
const Isometry3d kWorldB = MakeTransform(Eigen::Vector3d(-3, 0, 2.5), Eigen::Quaterniond(Eigen::AngleAxisd(-2.0, Eigen::Vector3d::UnitX())));

TfPose Pose(const Isometry3d& T) {
    const Eigen::Quaterniond q(T.linear());
    return {{T.translation().x(), T.translation().y(), T.translation().z()}, {q.x(), q.y(), q.z(), q.w()}};
}

void WriteBag(const std::filesystem::path& file, int frames) {
    WriteTwoCameraBag(file.string(), frames, Pose(kWorldBase), Pose(kBaseDepth), Pose(kDepthColor), Pose(kWorldB));
}

void ExpectPose(const Isometry3d& a, const Isometry3d& b) {
    EXPECT_LT((a.translation() - b.translation()).norm(), 1e-9);
    EXPECT_LT((a.linear() - b.linear()).norm(), 1e-9);
}

TEST(RosbagImport, TwoCamerasWithTheirIntrinsicsPosesAndImages) {
    ASSERT_TRUE(io::RosbagSupported());
    TempDir dir;
    WriteBag(dir / "people.bag", 5);
    const io::RosbagImportStats s = io::ImportRosbag(dir / "people.bag", dir / "rec");
    ASSERT_EQ(s.network.cameras.size(), 2u);
    EXPECT_TRUE(s.notes.empty()) << s.notes.front();
    io::RecordingReader reader(dir / "rec");
    const CameraInfo* k = reader.network().Find("kinect");
    const CameraInfo* x = reader.network().Find("xtion");
    ASSERT_TRUE(k && x);
    EXPECT_TRUE(k->has_depth && k->has_color);
    EXPECT_TRUE(x->has_depth && !x->has_color);
    EXPECT_DOUBLE_EQ(k->depth->fx(), 7.0);
    EXPECT_DOUBLE_EQ(k->color->fx(), 7.5);
    EXPECT_DOUBLE_EQ(k->depth->distortion()[0], 0.1);
    EXPECT_DOUBLE_EQ(k->depth->distortion()[3], 0.002);
    EXPECT_NEAR(k->rate_hz, 30.0, 0.01);
    ExpectPose(k->T_world_cam, kWorldBase * kBaseDepth);
    ExpectPose(k->T_cam_color, kDepthColor);
    ExpectPose(x->T_world_cam, kWorldB);
    EXPECT_EQ(reader.FrameCount("kinect"), 5u);
    EXPECT_EQ(reader.FrameCount("xtion"), 5u);
    int kinect = 0;
    while (auto f = reader.Next()) {
        if (f->camera_id == "kinect") {
            EXPECT_EQ(f->depth(3, 2), 2000 + kinect);
            ASSERT_EQ(f->color.channels(), 3);
            EXPECT_EQ(f->color(1, 1, 0), 30);  // BGR in, RGB out
            EXPECT_EQ(f->color(1, 1, 2), 10);
            EXPECT_EQ(f->stamp_ns, 100'000'000'000 + static_cast<Stamp>(std::llround(kinect * 1e9 / 30.0)));
            ++kinect;
        } else {
            EXPECT_EQ(f->depth(0, 0), 0);     // NaN: no depth
            EXPECT_EQ(f->depth(1, 0), 1250);  // 1.25 m in mm
        }
    }
    EXPECT_EQ(kinect, 5);
}

TEST(RosbagImport, SaysWhatItAssumed) {
    TempDir dir;
    WriteColorOnlyBag((dir / "notf.bag").string());
    const auto s = io::ImportRosbag(dir / "notf.bag", dir / "rec");
    ASSERT_EQ(s.network.cameras.size(), 1u);
    EXPECT_FALSE(s.network.cameras[0].has_depth);
    EXPECT_EQ(s.frames[0], 3u);
    std::string notes;
    for (const auto& n : s.notes) notes += n + "\n";
    EXPECT_NE(notes.find("tf does not know frame 'cam_optical': its pose is the identity"), std::string::npos) << notes;
    EXPECT_NE(notes.find("/cam/ir: encoding 'mono16' is not imported"), std::string::npos) << notes;
}

TEST(RosbagImport, RefusesWhatItCannotRead) {
    TempDir dir;
    std::ofstream(dir / "garbage.bag") << "#ROSBAG V2.0\nthis is not a bag";
    EXPECT_ERROR_CONTAINS(io::ImportRosbag(dir / "garbage.bag", dir / "a"), "not a readable ROS 1 bag");
    EXPECT_ERROR_CONTAINS(io::ImportRosbag(dir / "missing.bag", dir / "b"), "not a file");
    WriteTfOnlyBag((dir / "empty.bag").string());
    EXPECT_ERROR_CONTAINS(io::ImportRosbag(dir / "empty.bag", dir / "c"), "no sensor_msgs/Image topic");
    WriteDepthWithoutInfoBag((dir / "noinfo.bag").string());
    EXPECT_ERROR_CONTAINS(io::ImportRosbag(dir / "noinfo.bag", dir / "d"), "/cam/depth has no camera info on /cam/camera_info");
    WriteFisheyeBag((dir / "fisheye.bag").string());
    EXPECT_ERROR_CONTAINS(io::ImportRosbag(dir / "fisheye.bag", dir / "e"), "distortion model 'equidistant' is not supported");
    // A bag cut short: its first half.
    WriteBag(dir / "full.bag", 5);
    {
        std::ifstream in(dir / "full.bag", std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::ofstream(dir / "cut.bag", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    }
    EXPECT_THROW(io::ImportRosbag(dir / "cut.bag", dir / "f"), Error);
}

}  // namespace
}  // namespace percept::test
