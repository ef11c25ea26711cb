#include "percept/io/Calibration.hpp"
#include "percept/io/Recording.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <random>

namespace percept::io {
namespace {

NetworkInfo TwoCameras() {
    NetworkInfo net;
    net.name = "pair";
    CameraInfo a;
    a.id = "a";
    a.sensor = "kinect2";
    a.has_ir = true;
    a.depth = Intrinsics(32, 24, 30, 30, 15.5, 11.5);
    a.color = Intrinsics(64, 48, 60, 60, 31.5, 23.5);
    a.T_world_cam = MakeTransform({1, 0, 2}, Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5));
    CameraInfo b;
    b.id = "b";
    b.sensor = "kinect1";
    b.rate_hz = 15;
    b.has_color = false;
    b.depth = Intrinsics(20, 10, 20, 20, 9.5, 4.5);
    net.cameras = {a, b};
    return net;
}

Frame RandomFrame(const CameraInfo& cam, std::int64_t index, Stamp stamp, std::mt19937& rng) {
    Frame f;
    f.camera_id = cam.id;
    f.index = index;
    f.stamp_ns = stamp;
    std::uniform_int_distribution<int> depth(0, 8000), byte(0, 255);
    if (cam.has_depth) {
        f.depth = DepthImage(cam.depth->width(), cam.depth->height());
        for (std::size_t i = 0; i < f.depth.size(); ++i) f.depth.data()[i] = static_cast<std::uint16_t>(depth(rng));
    }
    if (cam.has_color) {
        f.color = ColorImage(cam.color->width(), cam.color->height(), 3);
        for (std::size_t i = 0; i < f.color.size(); ++i) f.color.data()[i] = static_cast<std::uint8_t>(byte(rng));
    }
    if (cam.has_ir) {
        f.ir = IrImage(cam.depth->width(), cam.depth->height());
        for (std::size_t i = 0; i < f.ir.size(); ++i) f.ir.data()[i] = static_cast<std::uint16_t>(rng());
    }
    return f;
}

TEST(Recording, RoundTripStreamsFramesInStampOrderAcrossCameras) {
    test::TempDir dir;
    const NetworkInfo net = TwoCameras();
    std::mt19937 rng(11);
    std::vector<Frame> written;
    {
        RecordingWriter w(dir.path(), net);
        // Camera a at 30 Hz, camera b at 15 Hz with a clock offset: asynchronous streams.
        for (int i = 0; i < 6; ++i) {
            written.push_back(RandomFrame(net.cameras[0], i, 1'000'000 + i * 33'333'333LL, rng));
            w.Write(written.back());
        }
        for (int i = 0; i < 3; ++i) {
            written.push_back(RandomFrame(net.cameras[1], 10 + i, 5'000'000 + i * 66'666'667LL, rng));
            w.Write(written.back());
        }
        EXPECT_EQ(w.frames_written(), 9u);
    }
    RecordingReader r(dir.path());
    EXPECT_EQ(r.network().name, "pair");
    EXPECT_EQ(r.FrameCount(), 9u);
    EXPECT_EQ(r.FrameCount("b"), 3u);
    EXPECT_EQ(r.FirstStamp(), 1'000'000);
    Stamp last = 0;
    int n = 0;
    while (auto f = r.Next()) {
        EXPECT_GE(f->stamp_ns, last);
        last = f->stamp_ns;
        const auto it = std::find_if(written.begin(), written.end(), [&](const Frame& w) {
            return w.camera_id == f->camera_id && w.index == f->index;
        });
        ASSERT_NE(it, written.end());
        EXPECT_EQ(f->stamp_ns, it->stamp_ns);
        EXPECT_EQ(f->depth, it->depth);
        EXPECT_EQ(f->color, it->color);
        EXPECT_EQ(f->ir, it->ir);
        ASSERT_TRUE(f->camera);
        EXPECT_EQ(f->camera->id, f->camera_id);
        EXPECT_TRUE(f->T_world_cam.isApprox(net.Find(f->camera_id)->T_world_cam, 1e-12));
        ++n;
    }
    EXPECT_EQ(n, 9);
    r.Rewind();
    EXPECT_EQ(r.Next()->camera_id, "a");
}

TEST(Recording, SelectsCamerasAndStreams) {
    test::TempDir dir;
    const NetworkInfo net = TwoCameras();
    std::mt19937 rng(12);
    {
        RecordingWriter w(dir.path(), net);
        w.Write(RandomFrame(net.cameras[0], 0, 100, rng));
        w.Write(RandomFrame(net.cameras[1], 0, 50, rng));
    }
    RecordingReaderOptions o;
    o.cameras = {"a"};
    o.load_color = false;
    RecordingReader r(dir.path(), o);
    auto f = r.Next();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->camera_id, "a");
    EXPECT_TRUE(f->color.empty());
    EXPECT_FALSE(f->depth.empty());
    EXPECT_FALSE(r.Next());
    o.cameras = {"zz"};
    EXPECT_ERROR_CONTAINS(RecordingReader(dir.path(), o), "no camera 'zz'");
}

TEST(Recording, WriterRejectsFramesThatContradictTheNetwork) {
    test::TempDir dir;
    const NetworkInfo net = TwoCameras();
    std::mt19937 rng(13);
    RecordingWriter w(dir.path(), net);
    Frame f = RandomFrame(net.cameras[0], 5, 1000, rng);
    w.Write(f);
    EXPECT_ERROR_CONTAINS(w.Write(f), "stamps and frame numbers must increase");
    Frame wrong = RandomFrame(net.cameras[0], 6, 2000, rng);
    wrong.depth = DepthImage(10, 10);
    EXPECT_ERROR_CONTAINS(w.Write(wrong), "depth image is 10x10, the camera's intrinsics say 32x24");
    Frame stranger = f;
    stranger.camera_id = "nobody";
    EXPECT_ERROR_CONTAINS(w.Write(stranger), "camera 'nobody', which is not in the recording");
    Frame color_on_b = RandomFrame(net.cameras[1], 1, 10, rng);
    color_on_b.color = ColorImage(4, 4, 3);
    EXPECT_ERROR_CONTAINS(w.Write(color_on_b), "camera 'b' has no color stream");
    w.Close();
    EXPECT_ERROR_CONTAINS(w.Write(RandomFrame(net.cameras[0], 9, 9000, rng)), "is closed");
}

TEST(Recording, WriterProtectsExistingData) {
    test::TempDir dir;
    test::WriteText(dir / "notes.txt", "precious");
    EXPECT_ERROR_CONTAINS(RecordingWriter(dir.path(), TwoCameras()), "not empty and holds no recording");
    test::TempDir rec;
    { RecordingWriter w(rec.path(), TwoCameras()); }
    EXPECT_ERROR_CONTAINS(RecordingWriter(rec.path(), TwoCameras()), "already holds a recording");
    RecordingWriterOptions o;
    o.overwrite = true;
    EXPECT_NO_THROW(RecordingWriter(rec.path(), TwoCameras(), o));
    // Overwriting deletes only what the format owns: the user's notes beside and inside the
    // recording stay.
    test::WriteText(rec / "notes.txt", "precious");
    test::WriteText(rec / "a" / "calibration-photo.txt", "precious too");
    EXPECT_NO_THROW(RecordingWriter(rec.path(), TwoCameras(), o));
    EXPECT_EQ(test::ReadText(rec / "notes.txt"), "precious");
    EXPECT_EQ(test::ReadText(rec / "a" / "calibration-photo.txt"), "precious too");
    // A folder with a network.yaml that is not a recording's (empty, or no camera indexes) is
    // not a recording: overwrite refuses to touch it.
    test::TempDir other;
    test::WriteText(other / "network.yaml", "");
    test::WriteText(other / "thesis.tex", "years of work");
    EXPECT_ERROR_CONTAINS(RecordingWriter(other.path(), TwoCameras(), o), "holds no recording");
    EXPECT_EQ(test::ReadText(other / "thesis.tex"), "years of work");
}

TEST(Recording, MissingOrCorruptImagesThrowOrAreSkippedAndCounted) {
    test::TempDir dir;
    const NetworkInfo net = TwoCameras();
    std::mt19937 rng(14);
    {
        RecordingWriter w(dir.path(), net);
        for (int i = 0; i < 4; ++i) w.Write(RandomFrame(net.cameras[1], i, 100 * (i + 1), rng));
    }
    std::filesystem::remove(dir / "b/depth/000001.png");
    test::WriteText(dir / "b/depth/000002.png", "garbage");
    {
        RecordingReader r(dir.path());
        EXPECT_TRUE(r.Next());
        EXPECT_ERROR_CONTAINS(r.Next(), "000001.png: no such image file");
    }
    RecordingReaderOptions o;
    o.skip_unreadable = true;
    RecordingReader r(dir.path(), o);
    int n = 0;
    while (r.Next()) ++n;
    EXPECT_EQ(n, 2);
    EXPECT_EQ(r.skipped_frames(), 2u);
}

TEST(Recording, MalformedIndexAndNetworkAreClearErrors) {
    test::TempDir dir;
    const NetworkInfo net = TwoCameras();
    { RecordingWriter w(dir.path(), net); }
    EXPECT_ERROR_CONTAINS(RecordingReader(dir / "nothing"), "no such recording folder");
    test::TempDir empty;
    EXPECT_ERROR_CONTAINS(RecordingReader(empty.path()), "not a recording (no network.yaml");
    const auto index = dir / "a/index.csv";
    test::WriteText(index, "index,stamp_ns,depth,color,ir\n0,12x,depth/000000.png,,\n");
    EXPECT_ERROR_CONTAINS(RecordingReader(dir.path()), "index.csv:2: column stamp_ns: '12x' is not an integer");
    test::WriteText(index, "index,stamp_ns,depth,color,ir\n0,1,depth/000000.png,\n");
    EXPECT_ERROR_CONTAINS(RecordingReader(dir.path()), "index.csv:2: expected 5 fields, got 4");
    test::WriteText(index, "frame,stamp\n");
    EXPECT_ERROR_CONTAINS(RecordingReader(dir.path()), "header is 'frame,stamp'");
    test::WriteText(index, "index,stamp_ns,depth,color,ir\n0,1,../../etc/passwd,,\n");
    EXPECT_ERROR_CONTAINS(RecordingReader(dir.path()), "must stay inside the camera folder");
    test::WriteText(dir / "b/index.csv", "index,stamp_ns,depth,color,ir\n0,1,,color/000000.png,\n");
    test::WriteText(index, "index,stamp_ns,depth,color,ir\n");
    EXPECT_ERROR_CONTAINS(RecordingReader(dir.path()), "a color file, but the camera has no color stream");
    std::filesystem::remove(dir / "b/index.csv");
    EXPECT_ERROR_CONTAINS(RecordingReader(dir.path()), "b/index.csv: missing");
    test::WriteText(dir / "network.yaml", "format: percept-network\nversion: 1\ncameras: []\n");
    EXPECT_ERROR_CONTAINS(RecordingReader(dir.path()), "the network has no camera");
}

TEST(Recording, RobotMountedCamerasFollowTheTrajectory) {
    test::TempDir dir;
    NetworkInfo net;
    CameraInfo cam;
    cam.id = "head";
    cam.has_color = false;
    cam.depth = Intrinsics(8, 6, 8, 8, 3.5, 2.5);
    cam.mount = Mount::kRobot;
    cam.T_world_cam = MakeTransform({0.1, 0, 1.0}, Eigen::Quaterniond::Identity());  // T_base_cam
    net.cameras = {cam};
    {
        RecordingWriter w(dir.path(), net);
        w.WriteRobotPose(0, PlanarPose(0, 0, 0));
        w.WriteRobotPose(1'000'000'000, PlanarPose(2, 0, 0));
        Frame f;
        f.camera_id = "head";
        f.depth = DepthImage(8, 6, 1, 1000);
        f.stamp_ns = 500'000'000;
        w.Write(f);
        f.index = 1;
        f.stamp_ns = 5'000'000'000;  // far after the last pose
        w.Write(f);
    }
    RecordingReader r(dir.path());
    EXPECT_EQ(r.robot_trajectory().size(), 2u);
    const auto f = r.Next();
    ASSERT_TRUE(f);
    EXPECT_LT((f->T_world_cam.translation() - Eigen::Vector3d(1.1, 0, 1.0)).norm(), 1e-9);
    EXPECT_ERROR_CONTAINS(r.Next(), "no robot pose near 5000000000 ns");
    std::filesystem::remove(dir / "robot/poses.csv");
    EXPECT_ERROR_CONTAINS(RecordingReader(dir.path()), "robot/poses.csv is missing");
    test::WriteText(dir / "robot/poses.csv", "stamp_ns,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,2\n");
    EXPECT_ERROR_CONTAINS(RecordingReader(dir.path()), "poses.csv:2: the quaternion is not of unit length");
}

TEST(Recording, GroundTruthAndMapRoundTrip) {
    test::TempDir dir;
    GroundTruthFrame t;
    t.stamp_ns = 42;
    PersonTruth p;
    p.id = 3;
    p.name = "ada";
    p.fallen = true;
    p.position = {1.0, 2.05, 0.0};
    p.skeleton[Joint::kNose].position = {1, 2, 1.7};
    p.skeleton[Joint::kNose].valid = true;
    p.skeleton[Joint::kLeftAnkle].position = {1, 2.1, 0.05};
    p.skeleton[Joint::kLeftAnkle].valid = true;
    t.people = {p};
    OccupancyGrid map(4, 3, 0.5, {-1, -1, 0});
    map.at(0, 0) = 100;
    map.at(1, 0) = 0;
    {
        RecordingWriter w(dir.path(), TwoCameras());
        w.WriteGroundTruth(t);
        t.stamp_ns = 43;
        w.WriteGroundTruth(t);
        EXPECT_ERROR_CONTAINS(w.WriteGroundTruth(t), "ground truth stamps must increase");
        w.WriteMap(map);
    }
    RecordingReader r(dir.path());
    ASSERT_TRUE(r.HasGroundTruth());
    const auto truth = r.ReadGroundTruth();
    ASSERT_EQ(truth.size(), 2u);
    ASSERT_EQ(truth[0].people.size(), 1u);
    const PersonTruth& q = truth[0].people[0];
    EXPECT_EQ(q.id, 3);
    EXPECT_EQ(q.name, "ada");
    EXPECT_TRUE(q.fallen);
    EXPECT_EQ(q.position, Eigen::Vector3d(1.0, 2.05, 0.0));
    EXPECT_EQ(q.skeleton.CountValid(), 2);
    EXPECT_EQ(q.skeleton[Joint::kLeftAnkle].position, Eigen::Vector3d(1, 2.1, 0.05));
    ASSERT_TRUE(r.HasMap());
    const OccupancyGrid m = r.ReadMap();
    EXPECT_EQ(m.cells(), map.cells());
    EXPECT_EQ(m.origin(), map.origin());

    EXPECT_ERROR_CONTAINS(GroundTruthFromJson("{\"stamp_ns\": 1, \"people\": [{\"id\": 1, \"joints\": {\"elbow\": [0,0,0]}}]}", "gt:1"),
                          "gt:1: unknown joint 'elbow'");
    EXPECT_ERROR_CONTAINS(GroundTruthFromJson("{\"stamp_ns\": 1, \"people\": [{\"id\": 1, \"joints\": {\"nose\": [0,0]}}]}", "gt:1"),
                          "must be [x, y, z]");
    EXPECT_ERROR_CONTAINS(GroundTruthFromJson("{\"stamp_ns\": 1, \"people\": [", "gt:2"), "gt:2: malformed ground truth");
}

}  // namespace
}  // namespace percept::io
