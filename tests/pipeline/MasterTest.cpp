// The master under faults: every cause is counted, and the person is still tracked.
#include "percept/pipeline/CameraNode.hpp"
#include "percept/pipeline/Master.hpp"

#include "TestSupport.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Random.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/pose/MoveNet.hpp"
#include "percept/pose/PoseNet.hpp"
#include "percept/reid/Gallery.hpp"
#include "percept/sim/Scenario.hpp"
#include "percept/sim/Simulator.hpp"
#include "percept/train/BodyPartTraining.hpp"

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <map>
#include <cmath>
#include <string>
#include <vector>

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

// Three RGB-only cameras around two people: each instant is triangulated once, when its three
// views are in; each view's skeleton joins one person; a camera that goes quiet delays nothing
// beyond the next instant.
class RgbOnly : public ::testing::Test {
protected:
    RgbOnly() {
        const Intrinsics k(1032, 776, 1000, 1000, 515.5, 387.5);
        for (int c = 0; c < 3; ++c) {
            CameraInfo cam;
            cam.id = "c" + std::to_string(c);
            cam.has_depth = false;
            cam.color = k;
            const double a = 2.0 * M_PI * c / 3.0;
            const Eigen::Vector3d centre(4 * std::cos(a), 4 * std::sin(a), 2.0);
            // Looking at the origin, z forward, y down.
            const Eigen::Vector3d z = (Eigen::Vector3d(0, 0, 1.0) - centre).normalized();
            const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
            const Eigen::Vector3d y = z.cross(x);
            cam.T_world_cam.linear() << x, y, z;
            cam.T_world_cam.translation() = centre;
            net.cameras.push_back(cam);
        }
        // Two people 0.8 m apart: joints in a column at their spot.
        for (double px : {-0.4, 0.4})
            for (int j = 0; j < kNumCocoJoints; ++j)
                people[px > 0].push_back(Eigen::Vector3d(px + 0.03 * (j % 4), 0.02 * (j % 3), 0.1 + 0.09 * j));
    }
    NodeOutput View(std::size_t c, Stamp t, bool swap_order = false) const {
        NodeOutput o;
        o.camera_id = net.cameras[c].id;
        o.stamp_ns = t;
        o.T_world_cam = net.cameras[c].T_world_cam;
        for (int p = 0; p < 2; ++p) {
            Skeleton2D s;
            for (int j = 0; j < kNumCocoJoints; ++j) {
                const Eigen::Vector3d q = net.cameras[c].T_world_cam.inverse() * people[p][static_cast<std::size_t>(j)];
                s.joints[j].pixel = net.cameras[c].color->Project(q);
                s.joints[j].score = 0.9f;
                s.joints[j].valid = true;
            }
            s.DeriveChest();
            o.skeletons_2d.push_back(s);
        }
        if (swap_order) std::swap(o.skeletons_2d[0], o.skeletons_2d[1]);
        return o;
    }
    NetworkInfo net;
    std::array<std::vector<Eigen::Vector3d>, 2> people;
};

TEST_F(RgbOnly, EachInstantIsTriangulatedOnceWithEveryViewInOnePerson) {
    PipelineConfig config;
    config.reorder_window_s = 0;
    std::size_t calls = 0;
    std::size_t stale = 0;
    Master master(net, config, [&](const NodeOutput& out, const track::SkeletonTracker& tracker) {
        ++calls;
        stale += tracker.newest_ns() < out.stamp_ns;  // called before its instant was tracked
    });
    for (int f = 0; f < 10; ++f)
        for (std::size_t c = 0; c < 3; ++c) master.Push(View(c, kSecond + f * kSecond / 25, c == 1));
    master.Finish();
    EXPECT_EQ(calls, 30u);
    EXPECT_EQ(stale, 0u);
    EXPECT_EQ(master.stats().instants_triangulated, 10u);
    EXPECT_EQ(master.stats().triangulated, 20u);  // two people a frame, never a mixed group
    EXPECT_EQ(master.tracker().stats().inputs, 10u);
    ASSERT_EQ(master.last_triangulated().size(), 2u);
    for (const Skeleton3D& s : master.last_triangulated()) {
        const int p = s[Joint::kNose].position.x() > 0;
        for (int j = 0; j < kNumCocoJoints; ++j)
            EXPECT_LT((s.joints[j].position - people[p][static_cast<std::size_t>(j)]).norm(), 1e-6) << j;
    }
    const auto tracks = master.Tracks();
    EXPECT_EQ(tracks.size(), 2u);
}

TEST_F(RgbOnly, AQuietCameraDelaysAnInstantOnlyUntilTheNextOne) {
    PipelineConfig config;
    config.reorder_window_s = 0;
    Master master(net, config);
    master.Push(View(0, kSecond));
    master.Push(View(1, kSecond));
    EXPECT_EQ(master.stats().instants_triangulated, 0u);  // waiting for c2
    master.Push(View(0, kSecond + kSecond / 25));         // the next instant: the first one goes
    EXPECT_EQ(master.stats().instants_triangulated, 1u);
    EXPECT_EQ(master.stats().triangulated, 2u);           // from two views
    master.Finish();
    EXPECT_EQ(master.stats().instants_triangulated, 2u);
    EXPECT_EQ(master.stats().triangulated, 2u);           // one view alone triangulates nothing
}

// Face descriptors of a person: a centre per person and noise per face, at the same/different
// distances the real crops measure (same ~0.40, different ~0.85; docs/results-faces.md).
struct FaceSource {
    Rng rng{5};
    std::map<int, FaceDescriptor> centres;
    FaceDescriptor Of(int person) {
        auto [it, fresh] = centres.try_emplace(person);
        if (fresh)
            for (auto& v : it->second) v = static_cast<float>(rng.Gaussian(0, 0.047));
        FaceDescriptor f = it->second;
        for (auto& v : f) v += static_cast<float>(rng.Gaussian(0, 0.025));
        return f;
    }
};

class MasterFaces : public ::testing::Test {
protected:
    MasterFaces() : master_(TwoCameras(), PipelineConfig{}) {}
    // Camera a sees `person` (none: -1) at x for `seconds` from t0, the face on every third frame.
    void Visit(int person, double x, Stamp t0, double seconds) {
        for (int i = 0; i < static_cast<int>(seconds * 30); ++i) {
            NodeOutput o = Output("a", t0 + i * kSecond / 30, {});
            if (person >= 0) o.skeletons.push_back(Person(x));
            if (person >= 0 && i % 3 == 0) o.faces.push_back({Person(x)[Joint::kNose].position, faces_.Of(person)});
            master_.Push(std::move(o));
        }
        master_.Finish();
    }
    Track Only() {
        const auto tracks = master_.Tracks();
        EXPECT_EQ(tracks.size(), 1u);
        return tracks.empty() ? Track{} : tracks[0];
    }
    FaceSource faces_;
    Master master_;
};

TEST_F(MasterFaces, APersonWhoLeavesAndComesBackGetsTheirIdentityUnderANewTrack) {
    Visit(0, 0.0, 0, 3.0);
    const Track first = Only();
    ASSERT_GE(first.stable_id, 0) << "the first visit was not given an identity";
    // The room stays empty for 15 s (past the tracker's re-acquisition: a new track id), then
    // the person comes back 1.5 m away.
    Visit(-1, 0.0, 3 * kSecond, 15.0);
    EXPECT_TRUE(master_.Tracks().empty());
    Visit(0, 1.5, 18 * kSecond, 3.0);
    const Track back = Only();
    EXPECT_NE(back.id, first.id);
    EXPECT_EQ(back.stable_id, first.stable_id);
    // Someone else in the same place gets another identity.
    Visit(-1, 0.0, 21 * kSecond, 15.0);
    Visit(1, 1.5, 36 * kSecond, 3.0);
    const Track other = Only();
    EXPECT_GE(other.stable_id, 0);
    EXPECT_NE(other.stable_id, first.stable_id);
    const auto& s = master_.face_reid()->stats();
    EXPECT_GE(s.tracks_ended, 2u);
    EXPECT_GT(s.assigned, 0u);
    EXPECT_EQ(master_.face_reid()->identifier().known().size(), 2u);
}

// The same when the camera sends nothing at all while the room is empty (it stopped): the
// stale track ends before the returning person is associated, so the return is a new track
// that gets the identity back by face.
TEST_F(MasterFaces, AfterAGapWithNoOutputsTheReturnIsANewTrackWithTheOldIdentity) {
    Visit(0, 0.0, 0, 3.0);
    const Track first = Only();
    ASSERT_GE(first.stable_id, 0);
    Visit(0, 1.5, 18 * kSecond, 3.0);  // nothing pushed from 3 s to 18 s
    const Track back = Only();
    EXPECT_NE(back.id, first.id);
    EXPECT_EQ(back.stable_id, first.stable_id);
    EXPECT_GE(master_.tracker().stats().tracks_removed, 1u);
}

TEST_F(MasterFaces, FacesAwayFromEveryHeadOrNotFiniteAreDroppedAndCounted) {
    Visit(0, 0.0, 0, 2.0);
    NodeOutput o = Output("a", 2 * kSecond, {Person(0)});  // the next frame
    o.faces.push_back({Eigen::Vector3d(3, 0, 3), faces_.Of(0)});  // nobody's head
    o.faces.push_back({Eigen::Vector3d(std::nan(""), 0, 3), faces_.Of(0)});
    FaceDescriptor bad = faces_.Of(0);
    bad[7] = std::numeric_limits<float>::infinity();
    o.faces.push_back({Person(0)[Joint::kNose].position, bad});
    const auto before = master_.face_reid()->stats();
    master_.Push(std::move(o));
    master_.Finish();
    const auto& after = master_.face_reid()->stats();
    EXPECT_EQ(after.unassigned - before.unassigned, 2u);
    EXPECT_EQ(master_.face_reid()->identifier().rejected_faces(), 1u);
    EXPECT_EQ(master_.Tracks().size(), 1u);
}

TEST(MasterFacesConfig, FacesCanBeTurnedOffAndBadKeysAreErrors) {
    const auto off = ParsePipelineConfig("faces: {enabled: false}\n", "t.yaml");
    EXPECT_FALSE(Master(TwoCameras(), off).face_reid());
    const auto on = ParsePipelineConfig("faces: {head_gate_m: 0.25, accept_probability: 0.9}\n", "t.yaml");
    EXPECT_DOUBLE_EQ(on.faces.head_gate_m, 0.25);
    EXPECT_DOUBLE_EQ(on.faces.identifier.accept_probability, 0.9);
    EXPECT_THROW(ParsePipelineConfig("faces: {accept_probability: 0.3}\n", "t.yaml"), Error);
    EXPECT_THROW(ParsePipelineConfig("faces: {head_gate: 1}\n", "t.yaml"), Error);
    EXPECT_THROW(ParsePipelineConfig("faces: {likelihood: /nonexistent.json}\n", "t.yaml"), Error);
    auto missing = on;
    missing.faces.gallery = "/nonexistent/people.db";
    EXPECT_THROW(Master(TwoCameras(), missing), Error);
    EXPECT_EQ(ParsePipelineConfig("faces: {detector: hog}\n", "t.yaml").faces.detector, reid::FaceDetectorKind::kHog);
    EXPECT_THROW(ParsePipelineConfig("faces: {detector: cnn}\n", "t.yaml"), Error);
    EXPECT_THROW(ParsePipelineConfig("faces: {save_gallery: true}\n", "t.yaml"), Error);  // no gallery to write
    const auto save = ParsePipelineConfig("faces: {save_gallery: true, gallery: /tmp/x.db}\n", "t.yaml");
    EXPECT_TRUE(save.faces.save_gallery);
}

// With save_gallery, the people one run met are in the gallery for the next: a person seen in
// one run is recognised in the next under the same identity; a gallery that cannot be written
// is reported, and the run's state is kept.
TEST_F(MasterFaces, SavedGalleryCarriesThePeopleToTheNextRun) {
    test::TempDir tmp;
    PipelineConfig c;
    c.faces.gallery = (tmp / "people.db").string();
    c.faces.save_gallery = true;
    master_ = Master(TwoCameras(), c);  // the gallery does not exist yet
    Visit(0, 0.0, 0, 3.0);
    const Track first = Only();
    ASSERT_GE(first.stable_id, 0);
    master_.SaveFaceGallery();  // the track is still live: its faces are saved with it
    EXPECT_EQ(master_.face_reid()->stats().saved, 1u);
    EXPECT_TRUE(master_.face_reid()->stats().save_error.empty());
    {
        const reid::Gallery g(tmp / "people.db", reid::Gallery::Mode::kReadOnly);
        const auto people = g.List();
        ASSERT_EQ(people.size(), 1u);
        EXPECT_EQ(people[0].id, first.stable_id);
        EXPECT_GT(people[0].faces, 0u);
    }
    // The next run: the same person is known from the start, someone else is new.
    master_ = Master(TwoCameras(), c);
    EXPECT_EQ(master_.face_reid()->identifier().known().size(), 1u);
    Visit(0, 1.0, 0, 3.0);
    EXPECT_EQ(Only().stable_id, first.stable_id);
    Visit(-1, 0.0, 3 * kSecond, 15.0);
    Visit(1, 1.0, 18 * kSecond, 3.0);
    EXPECT_NE(Only().stable_id, first.stable_id);
    master_.SaveFaceGallery();
    EXPECT_EQ(reid::Gallery(tmp / "people.db", reid::Gallery::Mode::kReadOnly).List().size(), 2u);
    // A gallery that cannot be written (its folder is a file): logged and counted, no throw.
    test::WriteText(tmp / "file", "x");
    c.faces.gallery = (tmp / "file" / "people.db").string();
    master_ = Master(TwoCameras(), c);
    Visit(0, 0.0, 0, 3.0);
    EXPECT_NO_THROW(master_.SaveFaceGallery());
    EXPECT_EQ(master_.face_reid()->stats().saved, 0u);
    EXPECT_FALSE(master_.face_reid()->stats().save_error.empty());
    EXPECT_GE(Only().stable_id, 0);  // the run's state is kept
}

// A camera without depth sends each face as a ray: it goes to the track whose head is near the
// ray, and is dropped when no head or two heads are.
TEST_F(MasterFaces, FacesFromCamerasWithoutDepthAreRaysThroughTheHead) {
    Visit(0, 0.0, 0, 2.0);  // a track at x = 0
    const auto& s0 = master_.face_reid()->stats();
    const std::size_t assigned0 = s0.assigned, unassigned0 = s0.unassigned;
    NodeOutput o = Output("a", 2 * kSecond, {Person(0)});
    const Eigen::Vector3d nose = Person(0)[Joint::kNose].position;  // in camera a's frame (identity pose)
    o.faces.push_back({nose.normalized(), faces_.Of(0), true});
    o.faces.push_back({(nose + Eigen::Vector3d(0.6, 0, 0)).normalized(), faces_.Of(0), true});  // beside the head
    o.faces.push_back({-nose.normalized(), faces_.Of(0), true});  // behind the camera
    master_.Push(std::move(o));
    master_.Finish();
    const auto& s = master_.face_reid()->stats();
    EXPECT_EQ(s.assigned - assigned0, 1u);
    EXPECT_EQ(s.unassigned - unassigned0, 2u);
}

// skeleton.fuse: two depth cameras send each person's points (the simulator's masks); the
// master fuses each person's clouds of one instant once and tracks the fused skeletons. Clouds
// of NaNs, an empty cloud and an output sent twice are survived and counted.
TEST(MasterFusion, EachInstantsPersonCloudsAreFusedOnceAndTracked) {
    if (nn::TryFindModelFile("percept/body_parts_forest.bpf").empty()) GTEST_SKIP() << "body-part forest not found";
    const sim::Simulator sim(sim::LoadScenario(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/dark-2cam.yaml"));
    PipelineConfig config;
    config.skeleton_source = "depth";
    config.depth_fuse = true;
    config.reorder_window_s = 0;
    std::size_t calls = 0;
    Master master(sim.network(), config, [&](const NodeOutput&, const track::SkeletonTracker&) { ++calls; });
    const int frames = 12;
    std::map<std::int64_t, Skeleton3D> truth;
    for (int f = 0; f < frames; ++f) {
        const double t = 2.0 + f / 30.0;
        const auto rendered = train::RenderInstant(sim, t);
        const auto views = train::TruthViews(sim, rendered, 500);
        for (std::size_t c = 0; c < rendered.size(); ++c) {
            NodeOutput o;
            o.camera_id = rendered[c].frame.camera_id;
            o.stamp_ns = static_cast<Stamp>(t * kSecond) + static_cast<Stamp>(c) * 2'000'000;
            o.frame_index = f;
            o.T_world_cam = rendered[c].frame.T_world_cam;
            for (const auto& v : views)
                if (v.camera == c) o.person_clouds.push_back(v.view.points_cam);
            if (f == 3 && c == 0) {  // garbage beside the real clouds
                o.person_clouds.push_back(std::vector<Eigen::Vector3f>(400, Eigen::Vector3f::Constant(NAN)));
                o.person_clouds.emplace_back();
            }
            master.Push(o);
            if (f == 5 && c == 1) master.Push(o);  // sent twice: dropped as a duplicate
        }
        if (f == frames - 1)
            for (const auto& p : sim.TruthAt(t).people) truth[p.id] = p.skeleton;
    }
    master.Finish();
    const MasterStats& st = master.stats();
    EXPECT_EQ(st.duplicates, 1u);
    EXPECT_EQ(st.depth_instants, static_cast<std::size_t>(frames));  // both cameras in each instant
    EXPECT_EQ(calls, 2u * frames);
    EXPECT_GE(st.fused_people, 2u * frames);  // 3 people walk in dark-2cam
    EXPECT_GE(st.fused_skeletons, 2u * frames);
    EXPECT_EQ(st.fused_people, st.fused_skeletons + st.fused_failed);
    EXPECT_EQ(st.tracker_errors, 0u);
    // Each fused track lies on a true person (mean joint error well under a body's width).
    const auto tracks = master.Tracks();
    ASSERT_GE(tracks.size(), 2u);
    for (const Track& tr : tracks) {
        ASSERT_TRUE(tr.skeleton);
        double best = 1e9;
        for (const auto& [id, g] : truth) {
            double sum = 0;
            int n = 0;
            for (int j = 0; j < kNumCocoJoints; ++j)
                if (tr.skeleton->joints[static_cast<std::size_t>(j)].valid && g.joints[static_cast<std::size_t>(j)].valid)
                    sum += (tr.skeleton->joints[static_cast<std::size_t>(j)].position - g.joints[static_cast<std::size_t>(j)].position).norm(), ++n;
            if (n) best = std::min(best, sum / n);
        }
        EXPECT_LT(best, 0.25) << "track " << tr.id;
    }
}

TEST(CameraNode, RegisteredColorMustMatchTheScaledDepthIntrinsics) {
    const Intrinsics depth(512, 424, 365, 365, 256, 212);
    EXPECT_TRUE(RegisteredToDepth(depth.Resized(1024, 848), depth, Isometry3d::Identity()));
    EXPECT_TRUE(RegisteredToDepth(depth, depth, Isometry3d::Identity()));
    // Same aspect ratio, another focal length: joints would be lifted from the wrong pixels.
    EXPECT_FALSE(RegisteredToDepth(Intrinsics(1024, 848, 1060, 1060, 512, 424), depth, Isometry3d::Identity()));
    EXPECT_FALSE(RegisteredToDepth(Intrinsics(1024, 848, 730, 730, 530, 424), depth, Isometry3d::Identity()));
    EXPECT_FALSE(RegisteredToDepth(Intrinsics(1920, 1080, 1060, 1060, 960, 540), depth, Isometry3d::Identity()));
    Isometry3d moved = Isometry3d::Identity();
    moved.translation().x() = 0.05;
    EXPECT_FALSE(RegisteredToDepth(depth, depth, moved));
    CameraInfo cam;
    cam.id = "k";
    cam.depth = depth;
    cam.color = Intrinsics(1024, 848, 1060, 1060, 512, 424);
    PipelineConfig config;
    config.people_detection = false;
    try {
        CameraNode node(cam, config, 0);
        ADD_FAILURE() << "an unregistered color camera was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("not registered"), std::string::npos) << e.what();
    }
}

// A camera without depth whose frames were stored at half its calibrated size: the node's 2D
// joints come out in the pixels of the color intrinsics the master triangulates with.
TEST(CameraNode, DepthlessJointsAreInTheColorIntrinsicsPixels) {
    if (nn::TryFindModelFile(nn::kPoseNetModel).empty() || nn::TryFindModelFile(nn::kMoveNetModel).empty() ||
        nn::TryFindModelFile(std::filesystem::path(nn::kSamplePhotosDir) / "sample1.jpg").empty())
        GTEST_SKIP() << "PoseNet, MoveNet or the sample photos not found: run scripts/fetch-models.sh";
    Frame frame;
    frame.color = io::ReadColor(nn::FindModelFile(std::filesystem::path(nn::kSamplePhotosDir) / "sample1.jpg"));
    const int w = frame.color.width(), h = frame.color.height();
    CameraInfo cam;
    cam.id = "rgb";
    cam.has_depth = false;
    cam.color = Intrinsics(2 * w, 2 * h, 2000, 2000, w - 0.5, h - 0.5);
    for (const char* estimator : {"posenet", "movenet"}) {
        PipelineConfig config;
        config.estimator = estimator;
        CameraNode node(cam, config, 0);
        const NodeOutput out = node.Process(frame, nullptr);
        std::unique_ptr<pose::PoseEstimator2D> est;
        if (config.estimator == "posenet") est = std::make_unique<pose::PoseNetEstimator>(config.posenet);
        else est = std::make_unique<pose::MoveNetEstimator>(config.movenet);
        const auto direct = est->Estimate(frame.color);
        ASSERT_EQ(out.skeletons_2d.size(), direct.size()) << estimator;
        ASSERT_FALSE(direct.empty()) << estimator;
        const Eigen::Vector2d a = out.skeletons_2d[0][Joint::kNose].pixel, b = direct[0][Joint::kNose].pixel;
        EXPECT_NEAR(a.x(), 2 * (b.x() + 0.5) - 0.5, 1e-6) << estimator;
        EXPECT_NEAR(a.y(), 2 * (b.y() + 0.5) - 0.5, 1e-6) << estimator;
    }
}

// MoveNet, the face models and sample3.jpg, for the nodes' real faces.
bool FaceModelsPresent() {
    for (const std::filesystem::path& m : {std::filesystem::path(nn::kMoveNetModel),
                                          std::filesystem::path("face-api/face_recognition_model-weights_manifest.json"),
                                          std::filesystem::path("face-api/ssd_mobilenetv1_model-weights_manifest.json"),
                                          std::filesystem::path(nn::kSamplePhotosDir) / "sample3.jpg"})
        if (nn::TryFindModelFile(m).empty()) return false;
    return std::filesystem::exists(reid::FaceFinderConfig{}.landmark_model);
}

// A real photo as the color of an RGB-D camera (registered, a flat depth of 2 m): the node finds
// the people's faces in their head regions and sends them at the lifted noses, at most
// detect_rate_hz times a second.
TEST(CameraNode, FindsRealFacesInTheHeadRegionsAndPlacesThemAtTheNoses) {
    if (!FaceModelsPresent()) GTEST_SKIP() << "models not found: run scripts/setup.sh and scripts/fetch-models.sh";
    Frame frame;
    frame.color = io::ReadColor(nn::FindModelFile(std::filesystem::path(nn::kSamplePhotosDir) / "sample3.jpg"));
    const int w = frame.color.width(), h = frame.color.height();
    frame.depth = DepthImage(w, h);
    for (std::size_t i = 0; i < frame.depth.size(); ++i) frame.depth.data()[i] = 2000;
    CameraInfo cam;
    cam.id = "rgbd";
    cam.depth = Intrinsics(w, h, 0.8 * w, 0.8 * w, w / 2.0 - 0.5, h / 2.0 - 0.5);
    cam.color = cam.depth;
    PipelineConfig config;
    config.estimator = "movenet";
    config.people_detection = false;
    config.faces.detect_rate_hz = 5;
    CameraNode node(cam, config, 0);
    frame.stamp_ns = kSecond;
    const NodeOutput out = node.Process(frame, nullptr);
    ASSERT_FALSE(out.faces.empty());
    EXPECT_EQ(node.stats().faces, out.faces.size());
    for (const FaceObservation& f : out.faces) {
        EXPECT_NEAR(f.head_cam.z(), 2.0, 0.2);  // the lifted nose on the flat depth
        bool at_a_nose = false;
        for (const Skeleton3D& s : out.skeletons)
            at_a_nose = at_a_nose || (s[Joint::kNose].valid && (s[Joint::kNose].position - f.head_cam).norm() < 1e-9);
        EXPECT_TRUE(at_a_nose);
    }
    // 0.1 s later is within the 0.2 s of 5 Hz: no faces; 0.2 s later: again.
    frame.stamp_ns = kSecond + kSecond / 10;
    EXPECT_TRUE(node.Process(frame, nullptr).faces.empty());
    frame.stamp_ns = kSecond + kSecond / 5;
    EXPECT_FALSE(node.Process(frame, nullptr).faces.empty());
    config.faces.detect_rate_hz = 0;
    CameraNode off(cam, config, 0);
    EXPECT_TRUE(off.Process(frame, nullptr).faces.empty());
}

// The same photo from a camera without depth, calibrated at twice the stored size: each face
// goes out as the ray through it, which projects back onto a face of the image.
TEST(CameraNode, CamerasWithoutDepthSendFacesAsRays) {
    if (!FaceModelsPresent()) GTEST_SKIP() << "models not found: run scripts/setup.sh and scripts/fetch-models.sh";
    Frame frame;
    frame.color = io::ReadColor(nn::FindModelFile(std::filesystem::path(nn::kSamplePhotosDir) / "sample3.jpg"));
    frame.stamp_ns = kSecond;
    const int w = frame.color.width(), h = frame.color.height();
    CameraInfo cam;
    cam.id = "rgb";
    cam.has_depth = false;
    cam.color = Intrinsics(2 * w, 2 * h, 1.6 * w, 1.6 * w, w - 0.5, h - 0.5);
    PipelineConfig config;
    config.estimator = "movenet";
    config.people_detection = false;
    CameraNode node(cam, config, 0);
    const NodeOutput out = node.Process(frame, nullptr);
    ASSERT_FALSE(out.faces.empty());
    ASSERT_FALSE(out.skeletons_2d.empty());
    for (const FaceObservation& f : out.faces) {
        EXPECT_TRUE(f.ray);
        EXPECT_NEAR(f.head_cam.norm(), 1.0, 1e-9);
        // The ray projects near a nose of the 2D skeletons (color intrinsics' pixels).
        const Eigen::Vector2d px = cam.color->Project(f.head_cam);
        double nearest = 1e9;
        for (const Skeleton2D& s : out.skeletons_2d)
            if (s[Joint::kNose].score > 0.3) nearest = std::min(nearest, (s[Joint::kNose].pixel - px).norm());
        EXPECT_LT(nearest, 0.1 * 2 * w) << "a face ray away from every nose";
    }
}

}  // namespace
}  // namespace percept::pipeline
