// The master under faults: every cause is counted, and the person is still tracked.
#include "percept/pipeline/Master.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace percept::pipeline {
namespace {

constexpr Stamp kSecond = 1'000'000'000;

NetworkInfo TwoCameras() {
    NetworkInfo n;
    for (const char* id : {"a", "b"}) {
        CameraInfo c;
        c.id = id;
        c.depth = Intrinsics(512, 424, 365, 365, 256, 212);
        c.color = c.depth;
        n.cameras.push_back(c);
    }
    return n;
}

// A standing person at (x, 0, 3) in the camera frame (identity pose: world = camera).
Skeleton3D Person(double x) {
    Skeleton3D s;
    for (int j = 0; j < kNumJoints; ++j) {
        Joint3D& q = s.joints[static_cast<std::size_t>(j)];
        q.position = {x + 0.02 * (j % 3), -0.8 + 0.1 * j, 3.0};
        q.covariance = 1e-4 * Eigen::Matrix3d::Identity();
        q.valid = true;
    }
    return s;
}

NodeOutput Output(const std::string& camera, Stamp t, std::vector<Skeleton3D> people) {
    NodeOutput o;
    o.camera_id = camera;
    o.stamp_ns = t;
    o.skeletons = std::move(people);
    return o;
}

class MasterFaults : public ::testing::Test {
protected:
    MasterFaults() : master_(TwoCameras(), Config()) {}
    static PipelineConfig Config() {
        PipelineConfig c;
        c.reorder_window_s = 0.1;
        return c;
    }
    // Both cameras see the person at 30 Hz from t0 for `seconds`.
    void Stream(Stamp t0, double seconds, bool camera_b = true) {
        for (int i = 0; i < static_cast<int>(seconds * 30); ++i) {
            const Stamp t = t0 + i * kSecond / 30;
            master_.Push(Output("a", t, {Person(0)}));
            if (camera_b) master_.Push(Output("b", t + 5'000'000, {Person(0)}));
        }
    }
    void ExpectTracked() {
        const auto tracks = master_.Tracks();
        ASSERT_EQ(tracks.size(), 1u);
        ASSERT_TRUE(tracks[0].skeleton);
        EXPECT_LT(((*tracks[0].skeleton)[Joint::kNose].position - Person(0)[Joint::kNose].position).norm(), 0.05);
    }
    Master master_;
};

TEST_F(MasterFaults, ACleanStreamIsTrackedWithNoFault) {
    Stream(kSecond, 1.0);
    master_.Finish();
    ExpectTracked();
    const MasterStats& s = master_.stats();
    EXPECT_EQ(s.received, 60u);
    EXPECT_EQ(s.processed, 60u);
    EXPECT_EQ(s.late + s.duplicates + s.unknown_camera + s.stamp_jumps + s.camera_stops + s.nan_joints, 0u);
}

TEST_F(MasterFaults, UnknownCameraIsDropped) {
    Stream(kSecond, 0.5);
    master_.Push(Output("intruder", kSecond + kSecond / 2, {Person(2)}));
    Stream(kSecond + kSecond / 2 + 1'000'000, 0.5);
    master_.Finish();
    EXPECT_EQ(master_.stats().unknown_camera, 1u);
    ExpectTracked();
}

TEST_F(MasterFaults, DuplicateAndBackwardStampsAreDropped) {
    Stream(kSecond, 0.5);
    master_.Push(Output("a", kSecond + 14 * kSecond / 30, {Person(0)}));  // the last one again
    master_.Push(Output("a", kSecond, {Person(0)}));                      // 0.5 s back: late
    Stream(kSecond + kSecond / 2, 0.5);
    master_.Finish();
    EXPECT_EQ(master_.stats().duplicates, 1u);
    EXPECT_EQ(master_.stats().late, 1u);
    ExpectTracked();
}

TEST_F(MasterFaults, AStampFarAheadIsDroppedWhileTheOthersLive) {
    Stream(kSecond, 0.5);
    master_.Push(Output("b", 100 * kSecond, {Person(0)}));  // a broken clock
    Stream(kSecond + kSecond / 2, 0.5);
    master_.Finish();
    EXPECT_EQ(master_.stats().stamp_jumps, 1u);
    EXPECT_EQ(master_.stats().late, 0u);  // the others were not made late by it
    ExpectTracked();
}

TEST_F(MasterFaults, ACameraThatStopsAndComesBackIsCounted) {
    Stream(kSecond, 0.5);
    Stream(kSecond + kSecond / 2, 2.0, /*camera_b=*/false);  // b silent for 2 s
    Stream(kSecond * 7 / 2, 0.5);
    master_.Finish();
    EXPECT_EQ(master_.stats().camera_stops, 1u);
    EXPECT_EQ(master_.stats().camera_restarts, 1u);
    ExpectTracked();
}

TEST_F(MasterFaults, NanJointsEmptyOutputsAndEmptySkeletonsAreIgnored) {
    Stream(kSecond, 0.5);
    Skeleton3D bad = Person(0);
    bad[Joint::kNose].position.x() = std::nan("");
    bad[Joint::kLeftWrist].covariance(0, 0) = INFINITY;
    Skeleton3D none = Person(0);
    for (auto& j : none.joints) j.valid = false;
    master_.Push(Output("a", kSecond + kSecond / 2, {bad, none}));
    master_.Push(Output("b", kSecond + kSecond / 2 + 5'000'000, {}));
    Stream(kSecond + kSecond / 2 + kSecond / 30, 0.5);
    master_.Finish();
    EXPECT_EQ(master_.stats().nan_joints, 2u);
    EXPECT_EQ(master_.stats().empty_skeletons, 1u);
    EXPECT_EQ(master_.stats().empty_outputs, 1u);
    ExpectTracked();
    for (const Track& t : master_.Tracks())
        for (const Joint3D& j : t.skeleton->joints)
            if (j.valid) {
                EXPECT_TRUE(j.position.allFinite());
            }
}

TEST_F(MasterFaults, OutputsWithinTheWindowAreReordered) {
    // b's outputs come 60 ms late (inside the 100 ms window): nothing is lost.
    for (int i = 0; i < 30; ++i) {
        const Stamp t = kSecond + i * kSecond / 30;
        master_.Push(Output("a", t, {Person(0)}));
        if (i >= 2) master_.Push(Output("b", t - 2 * kSecond / 30 + 1'000'000, {Person(0)}));
    }
    master_.Finish();
    EXPECT_EQ(master_.stats().late, 0u);
    EXPECT_EQ(master_.stats().processed, 58u);
    ExpectTracked();
}

}  // namespace
}  // namespace percept::pipeline
