// percept's messages: the codec (round trips, malformed messages refused, random mutations
// never crash) and the DDS bus (delivery, partitions, late-joining subscribers of heartbeats).
#include "TestSupport.hpp"

#include "percept/core/Random.hpp"
#include "percept/net/Bus.hpp"
#include "percept/net/ClockService.hpp"
#include "percept/net/Faults.hpp"
#include "percept/net/UdpStream.hpp"
#include "percept/net/internal/Codec.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <thread>

namespace percept::test {
namespace {

using namespace percept::net;

NodeOutput Sample() {
    NodeOutput o;
    o.camera_id = "cam-1_a";
    o.stamp_ns = 1234567890123;
    o.frame_index = 42;
    o.T_world_cam = MakeTransform(Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())));
    o.detections.push_back({{0.1, 0.2, 3.0}, {0.1, -0.6, 3.1}, 1.72, 0.8f});
    o.detections.push_back({{0.5, 0.2, 4.0}, {0.5, -0.5, 4.1}, 1.60, std::nanf("")});  // unclassified
    Skeleton3D s;
    s.id = 7;
    s.score = 0.9f;
    for (int j = 0; j < kNumJoints; j += 2) {
        auto& joint = s.joints[static_cast<std::size_t>(j)];
        joint.valid = true;
        joint.position = Eigen::Vector3d(j * 0.1, -j * 0.05, 3.0);
        joint.covariance = Eigen::Matrix3d::Identity() * 0.01 * (j + 1);
        joint.covariance(0, 1) = joint.covariance(1, 0) = 0.001;
        joint.confidence = 0.5f;
    }
    s.joints[1].position = Eigen::Vector3d::Constant(std::nan(""));  // invalid joint: anything goes
    o.skeletons.push_back(s);
    Skeleton2D k;
    k.score = 0.7f;
    k[Joint::kNose] = {{320.5, 200.25}, 0.9f, true};
    o.skeletons_2d.push_back(k);
    FaceObservation f;
    f.head_cam = Eigen::Vector3d(0.1, -0.7, 3.0);
    for (int i = 0; i < 128; ++i) f.descriptor[static_cast<std::size_t>(i)] = 0.01f * i;
    f.ray = true;
    o.faces.push_back(f);
    return o;
}

void ExpectEqual(const NodeOutput& a, const NodeOutput& b) {
    EXPECT_EQ(a.camera_id, b.camera_id);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
    EXPECT_EQ(a.frame_index, b.frame_index);
    EXPECT_LT(TranslationDistance(a.T_world_cam, b.T_world_cam), 1e-12);
    EXPECT_LT(RotationDistance(a.T_world_cam, b.T_world_cam), 1e-9);
    ASSERT_EQ(a.detections.size(), b.detections.size());
    EXPECT_EQ(a.detections[0].top_cam, b.detections[0].top_cam);
    EXPECT_TRUE(std::isnan(b.detections[1].confidence));
    ASSERT_EQ(b.skeletons.size(), 1u);
    for (int j = 0; j < kNumJoints; ++j) {
        const auto& x = a.skeletons[0].joints[static_cast<std::size_t>(j)];
        const auto& y = b.skeletons[0].joints[static_cast<std::size_t>(j)];
        EXPECT_EQ(x.valid, y.valid);
        if (!x.valid) continue;
        EXPECT_EQ(x.position, y.position);
        EXPECT_EQ(x.covariance, y.covariance);
    }
    EXPECT_EQ(b.skeletons[0].id, 7);
    ASSERT_EQ(b.skeletons_2d.size(), 1u);
    EXPECT_EQ(b.skeletons_2d[0][Joint::kNose].pixel, Eigen::Vector2d(320.5, 200.25));
    ASSERT_EQ(b.faces.size(), 1u);
    EXPECT_EQ(a.faces[0].descriptor, b.faces[0].descriptor);
    EXPECT_TRUE(b.faces[0].ray);
}

// A partition no other test process uses (ctest runs tests in parallel).
std::string UniquePartition() {
    std::random_device rd;
    return fmt::format("test-{}-{}", rd(), rd());
}

TEST(NetCodec, NodeOutputRoundTrips) {
    internal::NodeOutputEncoder encoder;
    const NodeOutput in = Sample();
    ExpectEqual(in, internal::Decode(encoder.Encode(in)));
}

TEST(NetCodec, MalformedNodeOutputsAreRefusedByName) {
    internal::NodeOutputEncoder encoder;
    const NodeOutput in = Sample();
    auto fresh = [&]() { return encoder.Encode(in); };  // a copy whose buffers are the encoder's

    auto m = fresh();
    m.skeletons._buffer[0].joints._buffer[0].p[2] = std::nan("");
    EXPECT_ERROR_CONTAINS(internal::Decode(m), "skeleton 0 joint 0 is not finite");
    m = fresh();
    m.skeletons._buffer[0].joints._length = 17;
    EXPECT_ERROR_CONTAINS(internal::Decode(m), "has 17 joints, not 18");
    m = fresh();
    m.T_world_cam.q[3] = 3.0;
    EXPECT_ERROR_CONTAINS(internal::Decode(m), "not a unit quaternion");
    m = fresh();
    m.T_world_cam.t[0] = 1e12;
    EXPECT_ERROR_CONTAINS(internal::Decode(m), "from the origin");
    m = fresh();
    std::memset(m.camera_id, 'x', sizeof(m.camera_id));
    EXPECT_ERROR_CONTAINS(internal::Decode(m), "camera id is not terminated");
    m = fresh();
    std::strcpy(m.camera_id, "../etc");
    EXPECT_ERROR_CONTAINS(internal::Decode(m), "is not [A-Za-z0-9_-]+");
    m = fresh();
    m.detections._length = 1000;
    EXPECT_ERROR_CONTAINS(internal::Decode(m), "1000 detections (at most 256)");
    m = fresh();
    m.faces._buffer[0].descriptor._length = 64;
    EXPECT_ERROR_CONTAINS(internal::Decode(m), "descriptor of 64 values");
    m = fresh();
    m.faces._buffer[0].descriptor._buffer[5] = INFINITY;
    EXPECT_ERROR_CONTAINS(internal::Decode(m), "descriptor is not finite");
    m = fresh();
    m.detections._buffer[0].height_m = -INFINITY;
    EXPECT_ERROR_CONTAINS(internal::Decode(m), "detection 0 height is not finite");

    NodeOutput big = in;
    big.detections.resize(257);
    EXPECT_ERROR_CONTAINS(encoder.Encode(big), "at most 256 detections");
    big = in;
    big.camera_id = std::string(80, 'c');
    EXPECT_ERROR_CONTAINS(encoder.Encode(big), "longer than 64 characters");
}

// Random bytes written over the message's numbers: every result is a clean NodeOutput with
// finite valid values, or a percept::Error; never a crash or a NaN that slips through.
TEST(NetCodec, RandomMutationsNeverCrashOrPassNonFiniteValues) {
    internal::NodeOutputEncoder encoder;
    const NodeOutput in = Sample();
    Rng rng(99);
    int refused = 0, accepted = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        auto m = encoder.Encode(in);
        // Mutate the plain numbers of the message and of its first skeleton's joints.
        std::vector<std::pair<unsigned char*, std::size_t>> regions = {
            {reinterpret_cast<unsigned char*>(&m.T_world_cam), sizeof(m.T_world_cam)},
            {reinterpret_cast<unsigned char*>(m.detections._buffer), sizeof(percept_msg_Detection) * m.detections._length},
            {reinterpret_cast<unsigned char*>(m.skeletons._buffer[0].joints._buffer), sizeof(percept_msgs_msg_dds__Joint3_) * kNumJoints},
            {reinterpret_cast<unsigned char*>(m.skeletons_2d._buffer[0].joints._buffer), sizeof(percept_msg_Joint2) * kNumJoints},
            {reinterpret_cast<unsigned char*>(m.faces._buffer[0].descriptor._buffer), sizeof(float) * 128},
            {reinterpret_cast<unsigned char*>(m.camera_id), sizeof(m.camera_id)},
        };
        const int flips = 1 + static_cast<int>(rng.Uniform() * 8);
        for (int f = 0; f < flips; ++f) {
            auto& [data, size] = regions[static_cast<std::size_t>(rng.Uniform() * regions.size()) % regions.size()];
            data[static_cast<std::size_t>(rng.Uniform() * size) % size] = static_cast<unsigned char>(rng.Next());
        }
        if (rng.Chance(0.2)) m.skeletons._buffer[0].joints._length = static_cast<std::uint32_t>(rng.Next() % 40);
        try {
            const NodeOutput out = internal::Decode(m);
            ++accepted;
            EXPECT_TRUE(out.T_world_cam.matrix().allFinite());
            for (const auto& s : out.skeletons) {
                for (const auto& j : s.joints) {
                    if (j.valid) {
                        EXPECT_TRUE(j.position.allFinite() && j.covariance.allFinite());
                    }
                }
            }
            for (const auto& d : out.detections) EXPECT_TRUE(d.centroid_cam.allFinite() && d.top_cam.allFinite());
            for (const auto& f : out.faces) {
                for (float v : f.descriptor) EXPECT_TRUE(std::isfinite(v));
            }
        } catch (const Error&) {
            ++refused;
        }
    }
    EXPECT_GT(refused, 100);
    EXPECT_GT(accepted, 100);
}

TEST(NetCodec, TracksAndStatusRoundTrip) {
    TracksMessage t;
    t.stamp_ns = 99;
    Track a;
    a.id = 3;
    a.stable_id = 12;
    a.name = "ada";
    a.position = {1, 2, 0};
    a.skeleton = Sample().skeletons[0];
    a.fallen = true;
    t.tracks.push_back(a);
    Track b;
    b.id = 4;
    t.tracks.push_back(b);
    internal::TracksEncoder te;
    const TracksMessage back = internal::Decode(te.Encode(t));
    ASSERT_EQ(back.tracks.size(), 2u);
    EXPECT_EQ(back.tracks[0].name, "ada");
    EXPECT_TRUE(back.tracks[0].fallen);
    ASSERT_TRUE(back.tracks[0].skeleton.has_value());
    EXPECT_FALSE(back.tracks[1].skeleton.has_value());

    NodeStatus s{"node-a", {"cam0", "cam1"}, 5, 29.5, 1000, 3, 12.5, "cam1: no frames for 5 s", 77, "0123456789abcdef"};
    internal::NodeStatusEncoder se;
    const NodeStatus sb = internal::Decode(se.Encode(s));
    EXPECT_EQ(sb.cameras, s.cameras);
    EXPECT_EQ(sb.message, s.message);
    EXPECT_EQ(sb.dropped, 3u);
    EXPECT_EQ(sb.started_ns, 77);
    EXPECT_EQ(sb.calibration, "0123456789abcdef");

    internal::ClockReplyEncoder ce;
    const ClockReply c = internal::Decode(ce.Encode({"node-a", 9, 100, 250, 260}));
    EXPECT_EQ(c.node, "node-a");
    EXPECT_EQ(c.seq, 9);
    EXPECT_EQ(c.node_send_ns, 260);
    // A reply sent before it was received is refused.
    EXPECT_THROW(internal::Decode(ce.Encode({"node-a", 9, 100, 260, 250})), Error);
}

TEST(NetBus, DeliversNodeOutputsWithinAPartitionOnly) {
    const std::string partition = UniquePartition();
    Bus bus({0, partition}), other({0, partition + "-other"});
    Subscriber<NodeOutput> sub(bus), foreign(other);
    Publisher<NodeOutput> pub(bus);
    for (int i = 0; i < 100 && pub.Matched() < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const NodeOutput in = Sample();
    pub.Publish(in);
    ASSERT_TRUE(sub.Wait(std::chrono::milliseconds(2000)));
    const auto got = sub.Take();
    ASSERT_EQ(got.size(), 1u);
    ExpectEqual(in, got[0]);
    EXPECT_EQ(sub.rejected(), 0u);
    EXPECT_FALSE(foreign.Wait(std::chrono::milliseconds(200)));
    EXPECT_TRUE(foreign.Take().empty());
}

// Two installations on different DDS domains, same partition name: nothing crosses.
TEST(NetBus, DifferentDomainsDoNotSeeEachOther) {
    const std::string partition = UniquePartition();
    Bus one({7, partition}), two({8, partition});
    Subscriber<NodeStatus> other(two), same(one);
    Publisher<NodeStatus> pub(one);
    pub.Publish({"node-a", {"cam0"}, 1, 30, 10, 0, 5, "", 0, ""});
    ASSERT_TRUE(same.Wait(std::chrono::milliseconds(2000)));
    EXPECT_EQ(same.Take().size(), 1u);
    EXPECT_FALSE(other.Wait(std::chrono::milliseconds(300)));
    EXPECT_TRUE(other.Take().empty());
}

TEST(NetBus, ALateSubscriberGetsEveryNodesLastHeartbeat) {
    const std::string partition = UniquePartition();
    Bus bus({0, partition});
    Publisher<NodeStatus> pub(bus);
    pub.Publish({"node-a", {"cam0"}, 1, 30, 10, 0, 5, "", 0, ""});
    pub.Publish({"node-a", {"cam0"}, 2, 30, 20, 0, 5, "", 0, ""});
    pub.Publish({"node-b", {"cam1"}, 3, 15, 7, 1, 9, "slow", 0, ""});
    Bus late({0, partition});
    Subscriber<NodeStatus> sub(late);
    std::vector<NodeStatus> got;
    for (int i = 0; i < 50 && got.size() < 2; ++i) {
        sub.Wait(std::chrono::milliseconds(100));
        for (auto& s : sub.Take()) got.push_back(s);
    }
    ASSERT_EQ(got.size(), 2u);  // one per node: the latest
    std::sort(got.begin(), got.end(), [](const auto& x, const auto& y) { return x.node < y.node; });
    EXPECT_EQ(got[0].frames, 20u);
    EXPECT_EQ(got[1].message, "slow");
}

// The master's calibration is kept for nodes and clients that join later, decoded whole (the
// fingerprints agree), and one whose fingerprint does not match what it holds is refused.
TEST(NetBus, TheNetworkCalibrationReachesLateJoinersWhole) {
    const std::string partition = UniquePartition();
    NetworkInfo net;
    net.name = "lab";
    CameraInfo a;
    a.id = "cam0";
    a.sensor = "kinect2";
    a.depth = Intrinsics(512, 424, 365.1, 365.2, 255.9, 211.8, {0.09, -0.27, 0.001, -0.002, 0.1, 0, 0, 0});
    a.color = Intrinsics(1920, 1080, 1060, 1061, 960, 540);
    a.T_cam_color.translation() = Eigen::Vector3d(0.052, 0, 0);
    a.T_world_cam = Isometry3d(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, 0.5, 0.8).normalized()));
    a.T_world_cam.translation() = Eigen::Vector3d(0.2, 0.3, 2.6);
    CameraInfo b = a;
    b.id = "cam1";
    b.has_color = false;
    b.color.reset();
    b.mount = Mount::kRobot;
    b.rate_hz = 15;
    net.cameras = {a, b};
    Bus bus({0, partition});
    Publisher<NetworkCalibrationMessage> pub(bus);
    pub.Publish({net, 42, CalibrationFingerprint(net.cameras)});
    Bus late({0, partition});
    Subscriber<NetworkCalibrationMessage> sub(late);
    std::vector<NetworkCalibrationMessage> got;
    for (int i = 0; i < 50 && got.empty(); ++i) {
        sub.Wait(std::chrono::milliseconds(100));
        got = sub.Take();
    }
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].network.name, "lab");
    EXPECT_EQ(got[0].stamp_ns, 42);
    ASSERT_EQ(got[0].network.cameras.size(), 2u);
    EXPECT_EQ(CalibrationFingerprint(got[0].network.cameras), CalibrationFingerprint(net.cameras));
    EXPECT_EQ(got[0].network.cameras[1].mount, Mount::kRobot);
    EXPECT_FALSE(got[0].network.cameras[1].color.has_value());
    EXPECT_DOUBLE_EQ(got[0].network.cameras[0].depth->distortion()[1], -0.27);

    pub.Publish({net, 43, "0123456789abcdef"});  // a fingerprint that is not its cameras'
    for (int i = 0; i < 20 && sub.rejected() == 0; ++i) {
        sub.Wait(std::chrono::milliseconds(100));
        EXPECT_TRUE(sub.Take().empty());
    }
    EXPECT_EQ(sub.rejected(), 1u);
    EXPECT_NE(sub.last_rejection().find("fingerprint"), std::string::npos) << sub.last_rejection();
}

TEST(NetBus, RefusesABadDomainOrPartition) {
    EXPECT_ERROR_CONTAINS(Bus({999, "p"}), "domain id is 0..230");
    EXPECT_ERROR_CONTAINS(Bus({0, "two words"}), "partition 'two words'");
    EXPECT_ERROR_CONTAINS(Bus({0, ""}), "partition ''");
}

// ROS 2's names: the type as rosidl registers percept_msgs/msg/Tracks on DDS, the topic
// /percept/tracks as "rt/percept/tracks", outside any partition with BusConfig::ros2 (a
// subscriber in another partition gets it; without ros2 it does not).
TEST(NetBus, TracksFollowRos2NamingOutsideThePartition) {
    EXPECT_STREQ(percept_msgs_msg_dds__Tracks__desc.m_typename, "percept_msgs::msg::dds_::Tracks_");
    const std::string partition = UniquePartition();
    Bus master({0, partition, true}), ros({0, partition + "-ros", true}), other({0, partition + "-other"});
    Publisher<TracksMessage> pub(master);
    Subscriber<TracksMessage> ros_sub(ros), other_sub(other);
    for (int i = 0; i < 100 && pub.Matched() < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    TracksMessage m;
    m.stamp_ns = 5;
    m.tracks.emplace_back().id = 3;
    pub.Publish(m);
    ASSERT_TRUE(ros_sub.Wait(std::chrono::milliseconds(2000)));
    const auto got = ros_sub.Take();
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].tracks.at(0).id, 3);
    EXPECT_FALSE(other_sub.Wait(std::chrono::milliseconds(200)));
}

// The clock exchange over DDS between two participants of this process: a node clock 200 ms
// ahead is found within a millisecond after a few exchanges, and a node restarted is forgotten.
TEST(NetClock, TheMasterFindsANodesOffsetOverDds) {
    const std::string partition = UniquePartition();
    Bus master_bus({0, partition}), node_bus({0, partition});
    ClockMaster master(master_bus, std::chrono::milliseconds(100));
    ClockResponder node(node_bus, "node-a", [] { return SystemNowNs() + 200'000'000; });
    ClockEstimate e;
    for (int i = 0; i < 100 && e.samples < 5; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        e = master.Estimate("node-a");
    }
    ASSERT_TRUE(e.valid);
    EXPECT_GE(node.answered(), 5u);
    EXPECT_NEAR(e.OffsetAt(SystemNowNs()) * 1e-6, 200.0, 1.0);
    EXPECT_LT(e.bound_ms, 20.0);
    EXPECT_FALSE(master.Estimate("node-b").valid);
    // A restart: the old estimate stands until the node's next reply, then starts over.
    const std::size_t before = master.Estimate("node-a").samples;
    master.Reset("node-a");
    EXPECT_TRUE(master.Estimate("node-a").valid);
    std::size_t after = before;
    for (int i = 0; i < 100 && after >= before; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        after = master.Estimate("node-a").samples;
    }
    EXPECT_LT(after, before);
}

TEST(NetFaults, LosesRepeatsAndReordersAsAsked) {
    FaultOptions o;
    o.loss = 0.1;
    o.duplicate = 0.1;
    o.reorder = 0.2;
    o.delay_ms = 100;
    o.seed = 3;
    FaultInjector<int> f(o);
    using C = std::chrono::steady_clock;
    const C::time_point t0{};
    for (int i = 0; i < 5000; ++i) f.Push(i, t0 + std::chrono::milliseconds(i));
    EXPECT_TRUE(f.Pop(t0 + std::chrono::milliseconds(99)).empty());  // everything is 100 ms late
    const auto out = f.Flush();
    EXPECT_NEAR(f.stats().lost / 5000.0, 0.1, 0.02);
    EXPECT_NEAR(f.stats().duplicated / 5000.0, 0.09, 0.02);
    EXPECT_EQ(out.size(), 5000 - f.stats().lost + f.stats().duplicated);
    std::size_t backwards = 0;
    for (std::size_t i = 1; i < out.size(); ++i) backwards += out[i] < out[i - 1];
    EXPECT_GT(backwards, 200u);
    FaultInjector<int> clean(FaultOptions{});
    for (int i = 0; i < 100; ++i) clean.Push(i);
    const auto same = clean.Pop();
    ASSERT_EQ(same.size(), 100u);
    EXPECT_TRUE(std::is_sorted(same.begin(), same.end()));
    FaultOptions bad;
    bad.loss = 2;
    EXPECT_ERROR_CONTAINS(FaultInjector<int>{bad}, "injected loss is a probability in [0, 1]");
}

// OpenPTrack's layout: a header {seq, stamp {sec, nsec}, frame_id}, "people_tracks" and
// "pose_tracks"; an update too big for one datagram is split into whole JSON objects.
TEST(NetUdp, PacketsFollowOpenPTracksLayoutAndSplitWhenLarge) {
    TracksMessage m;
    m.stamp_ns = 12'500'000'001;
    for (int i = 0; i < 12; ++i) {
        Track t;
        t.id = i;
        t.position = Eigen::Vector3d(i, -i, 0);
        t.first_seen_ns = 10'000'000'000;
        Skeleton3D s;
        for (auto& j : s.joints) j.valid = true, j.position = Eigen::Vector3d(i, 1, 1.5), j.confidence = 0.5f;
        t.skeleton = s;
        if (i == 3) t.stable_id = 7, t.name = "ada";
        m.tracks.push_back(t);
    }
    Track p;
    p.id = 40;
    p.height_m = 1.7;
    p.first_seen_ns = 12'000'000'000;
    const auto one = OpenPTrackPackets(m, {p}, 9);
    ASSERT_EQ(one.size(), 2u);
    const auto people = nlohmann::json::parse(one[0]);
    EXPECT_EQ(people["header"]["seq"], 9);
    EXPECT_EQ(people["header"]["stamp"]["sec"], 12);
    EXPECT_EQ(people["header"]["stamp"]["nsec"], 500'000'001);
    EXPECT_EQ(people["header"]["frame_id"], "world");
    ASSERT_EQ(people["people_tracks"].size(), 1u);
    EXPECT_DOUBLE_EQ(people["people_tracks"][0]["height"].get<double>(), 1.7);
    EXPECT_NEAR(people["people_tracks"][0]["age"].get<double>(), 0.5, 1e-6);
    const auto pose = nlohmann::json::parse(one[1]);
    ASSERT_EQ(pose["pose_tracks"].size(), 12u);
    EXPECT_EQ(pose["pose_tracks"][3]["face_name"], "ada");
    EXPECT_EQ(pose["pose_tracks"][3]["stable_id"], 7);
    EXPECT_FALSE(pose["pose_tracks"][2].contains("stable_id"));
    EXPECT_EQ(pose["pose_tracks"][0]["joints"].size(), static_cast<std::size_t>(kNumJoints));
    EXPECT_TRUE(pose["pose_tracks"][0]["joints"].contains("HEAD"));
    EXPECT_TRUE(pose["pose_tracks"][0]["joints"].contains("LEFT_ANKLE"));
    EXPECT_DOUBLE_EQ(pose["pose_tracks"][5]["joints"]["CHEST"]["z"].get<double>(), 1.5);
    // 3000 bytes at most: several pose packets, every track once, each packet whole JSON.
    const auto split = OpenPTrackPackets(m, {p}, 10, 3000);
    ASSERT_GT(split.size(), 3u);
    std::size_t tracks = 0;
    for (std::size_t i = 1; i < split.size(); ++i) {
        EXPECT_LE(split[i].size(), 3000u);
        const auto j = nlohmann::json::parse(split[i]);
        EXPECT_EQ(j["header"]["seq"], 10);
        tracks += j["pose_tracks"].size();
    }
    EXPECT_EQ(tracks, 12u);
    EXPECT_ERROR_CONTAINS(ParseUdpTarget("nohost"), "not HOST:PORT");
    EXPECT_ERROR_CONTAINS(ParseUdpTarget("h:0"), "port is 1..65535");
    EXPECT_ERROR_CONTAINS(ParseUdpTarget("h:12x"), "port is 1..65535");
    EXPECT_EQ(ParseUdpTarget("[::1]:21234").host, "::1");
    EXPECT_EQ(ParseUdpTarget("10.0.0.2:21234").port, 21234);
}

}  // namespace
}  // namespace percept::test
