// The skeleton tracker on the simulated office: four asynchronous cameras at 30/25 Hz see the
// ground-truth joints of three people with 2 cm noise; the tracker must keep one track per
// person, never switch identities, and be more accurate than the measurements.
#include "percept/sim/Simulator.hpp"
#include "percept/track/SkeletonTracker.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace percept::track {
namespace {

struct RunningError {
    double sum = 0;
    int n = 0, missing = 0;
    void Add(double e) { sum += e, ++n; }
    double Mean() const { return n ? sum / n : 0; }
};

struct Capture {
    double t;
    std::size_t camera;
};

class OfficeStream {
public:
    OfficeStream() : sim_(sim::LoadScenario(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/office-4cam.yaml")) {
        const auto& cams = sim_.scenario().cameras;
        for (std::size_t c = 0; c < cams.size(); ++c) {
            const double period = 1.0 / cams[c].rate_hz, phase = 0.007 * static_cast<double>(c);
            for (double t = phase; t < 8.0; t += period) captures_.push_back({t, c});
        }
        std::sort(captures_.begin(), captures_.end(), [](const Capture& a, const Capture& b) { return a.t < b.t; });
    }

    // What camera c sees at t: every person's joints inside its image and range, in its frame.
    NodeOutput Observe(const Capture& cap, std::mt19937& rng, double sigma) const {
        const sim::CameraSpec& spec = sim_.scenario().cameras[cap.camera];
        const Isometry3d T_world_cam = sim::LookAt(spec.position, spec.look_at);
        NodeOutput out;
        out.camera_id = spec.id;
        out.stamp_ns = sim::kEpochNs + static_cast<Stamp>(cap.t * 1e9);
        out.T_world_cam = T_world_cam;
        std::normal_distribution<double> n(0, sigma);
        for (const PersonTruth& p : sim_.TruthAt(cap.t).people) {
            Skeleton3D s = p.skeleton.Transformed(T_world_cam.inverse());
            int seen = 0;
            for (Joint3D& j : s.joints) {
                const bool in_view = j.position.z() > 0.5 && j.position.z() < 6.0 &&
                                     spec.sensor.depth.Contains(spec.sensor.depth.Project(j.position));
                j.valid = in_view;
                j.position += Eigen::Vector3d(n(rng), n(rng), n(rng));
                j.covariance = sigma * sigma * Eigen::Matrix3d::Identity();
                seen += in_view;
            }
            s.DeriveChest();
            if (seen >= 5) out.skeletons.push_back(s);
        }
        return out;
    }

    const std::vector<Capture>& captures() const { return captures_; }
    const sim::Simulator& sim() const { return sim_; }

private:
    sim::Simulator sim_;
    std::vector<Capture> captures_;
};

TEST(SkeletonTracker, OneStableTrackPerPersonAndBetterThanTheMeasurements) {
    OfficeStream stream;
    std::mt19937 rng(3);
    SkeletonTracker tracker;
    std::map<std::int64_t, std::int64_t> track_of_person;  // person id -> track id
    int switches = 0, checks = 0;
    double tracked_err = 0, raw_err = 0;
    int tracked_n = 0;
    for (const Capture& cap : stream.captures()) {
        const NodeOutput out = stream.Observe(cap, rng, 0.02);
        tracker.Process(out);
        if (cap.t < 1.0 || cap.camera != 0) continue;  // warm-up; check at one camera's rate
        const auto tracks = tracker.Tracks();
        const GroundTruthFrame truth = stream.sim().TruthAt(cap.t);
        EXPECT_EQ(tracks.size(), truth.people.size()) << "t=" << cap.t;
        for (const PersonTruth& p : truth.people) {
            // The nearest track by chest.
            const Track* best = nullptr;
            double best_d = 1e9;
            for (const Track& t : tracks) {
                const double d = (t.skeleton->joints[Index(Joint::kChest)].position - p.skeleton[Joint::kChest].position).norm();
                if (d < best_d) {
                    best_d = d;
                    best = &t;
                }
            }
            ASSERT_NE(best, nullptr);
            EXPECT_LT(best_d, 0.15) << "person " << p.id << " t=" << cap.t;
            auto [it, fresh] = track_of_person.emplace(p.id, best->id);
            if (!fresh && it->second != best->id) {
                ++switches;
                it->second = best->id;
            }
            ++checks;
            for (int j = 0; j < kNumCocoJoints; ++j) {
                const Joint3D& tj = best->skeleton->joints[j];
                if (!tj.valid) continue;
                tracked_err += (tj.position - p.skeleton.joints[j].position).norm();
                ++tracked_n;
            }
        }
    }
    raw_err = 0.02 * std::sqrt(8.0 / M_PI);  // mean norm of 3-D Gaussian noise of sigma 2 cm
    EXPECT_GT(checks, 100);
    EXPECT_EQ(switches, 0);
    const double mean = tracked_err / tracked_n;
    std::cout << "tracked joint error " << mean * 1000 << " mm vs measurement noise " << raw_err * 1000 << " mm\n";
    EXPECT_LT(mean, raw_err);
    EXPECT_EQ(tracker.stats().late_inputs, 0u);
}

TEST(SkeletonTracker, BadInputIsCountedNotApplied) {
    SkeletonTracker tracker;
    NodeOutput out;
    out.camera_id = "a";
    out.stamp_ns = 1'000'000'000;
    Skeleton3D s;
    for (int j = 0; j < kNumJoints; ++j) {
        s.joints[static_cast<std::size_t>(j)].position = {1, 1, 1.0 + 0.05 * j};
        s.joints[static_cast<std::size_t>(j)].valid = true;
    }
    s[Joint::kNose].position = {NAN, 0, 0};
    Skeleton3D few;  // too few joints to start a track, 2 m away
    few[Joint::kChest].position = {3, 3, 1};
    few[Joint::kChest].valid = true;
    out.skeletons = {s, Skeleton3D{}, few};  // the second has no valid joint
    tracker.Process(out);
    EXPECT_EQ(tracker.stats().invalid_joints, 1u);
    EXPECT_EQ(tracker.stats().empty_skeletons, 1u);
    EXPECT_EQ(tracker.stats().not_started, 1u);
    EXPECT_EQ(tracker.size(), 1u);
    out.stamp_ns = 500'000'000;  // older than what was processed
    tracker.Process(out);
    EXPECT_EQ(tracker.stats().late_inputs, 1u);
    // A track unseen past its timeout is removed: memory stays bounded.
    NodeOutput later;
    later.stamp_ns = 5'000'000'000;
    tracker.Process(later);
    EXPECT_EQ(tracker.size(), 0u);
    EXPECT_EQ(tracker.stats().tracks_removed, 1u);
}

// Bearing-only: with exact pixels in two views and a triangulated skeleton 5 cm off, the
// per-view updates track the joints much closer than updates with the triangulated joints; a
// joint the triangulation lacks (one view) is not updated from the views either.
TEST(SkeletonTracker, BearingOnlyUpdatesUseEachViewsPixels) {
    const Intrinsics k(640, 480, 500, 500, 319.5, 239.5);
    const std::vector<Isometry3d> cams = {sim::LookAt({0, -4, 1.5}, {0, 0, 1}), sim::LookAt({4, 0.5, 1.5}, {0, 0, 1})};
    auto run = [&](bool bearing) {
        SkeletonTrackerConfig c;
        c.bearing_update = bearing;
        c.confirm_hits = 1;
        SkeletonTracker tracker(c);
        std::mt19937 rng(3);
        std::normal_distribution<double> n(0, 0.05);
        RunningError err;
        for (int f = 0; f < 60; ++f) {
            const double t = f / 25.0;
            Skeleton3D truth;
            for (int j = 0; j < kNumJoints; ++j) {
                truth.joints[static_cast<std::size_t>(j)].position = {0.3 * t + 0.02 * j, 0.01 * j, 0.4 + 0.07 * j};
                truth.joints[static_cast<std::size_t>(j)].valid = true;
            }
            Skeleton3D measured = truth;
            for (Joint3D& j : measured.joints) {
                j.position += Eigen::Vector3d(n(rng), n(rng), n(rng));
                j.covariance = 0.05 * 0.05 * Eigen::Matrix3d::Identity();
            }
            if (f > 10) measured[Joint::kRightWrist].valid = false;  // triangulation lost it
            std::vector<BearingView> views;
            for (const Isometry3d& T : cams) {
                BearingView v{k, T, {}};
                for (int j = 0; j < kNumJoints; ++j) {
                    auto& q = v.skeleton.joints[static_cast<std::size_t>(j)];
                    q.pixel = k.Project(T.inverse() * truth.joints[static_cast<std::size_t>(j)].position);
                    q.score = 1.0f;
                    q.valid = true;
                }
                views.push_back(v);
            }
            NodeOutput out;
            out.camera_id = "triangulated";
            out.stamp_ns = static_cast<Stamp>(t * 1e9) + 1;
            out.skeletons = {measured};
            const std::vector<std::vector<BearingView>> all = {views};
            tracker.Process(out, &all);
            const auto tracks = tracker.Tracks();
            if (f < 20 || tracks.size() != 1 || !tracks[0].skeleton) continue;
            for (Joint j : {Joint::kLeftShoulder, Joint::kLeftHip, Joint::kRightWrist}) {
                const Joint3D& e = (*tracks[0].skeleton)[j];
                if (e.valid) err.Add((e.position - truth[j].position).norm());
                else if (j == Joint::kRightWrist) err.missing++;
            }
        }
        EXPECT_EQ(tracker.stats().bearing_updates > 0, bearing);
        return err;
    };
    const RunningError tri = run(false), bearing = run(true);
    EXPECT_GT(tri.missing, 0);  // the lost wrist stops being reported ...
    EXPECT_EQ(bearing.missing, tri.missing);  // ... with the views too
    EXPECT_LT(bearing.Mean(), 0.5 * tri.Mean()) << bearing.Mean() << " vs " << tri.Mean();
}

// A joint whose measurements are all rejected coasts in its filter but is not fresh: after the
// report timeout it is no longer reported, while the measured joints are.
TEST(SkeletonTracker, AJointCoastingThroughRejectionsIsNotReportedAsFresh) {
    SkeletonTrackerConfig cfg;
    cfg.reinit_after_rejections = 1000;  // keep rejecting
    SkeletonTracker tracker(cfg);
    auto person = [](double wrist_dx) {
        Skeleton3D s;
        for (int j = 0; j < kNumJoints; ++j) {
            s.joints[static_cast<std::size_t>(j)].position = {1, 1, 0.2 + 0.08 * j};
            s.joints[static_cast<std::size_t>(j)].covariance = 1e-4 * Eigen::Matrix3d::Identity();
            s.joints[static_cast<std::size_t>(j)].valid = true;
        }
        s[Joint::kLeftWrist].position.x() += wrist_dx;
        return s;
    };
    Stamp t = 1'000'000'000;
    auto feed = [&](double wrist_dx, int n) {
        for (int i = 0; i < n; ++i, t += 33'000'000) {
            NodeOutput out;
            out.camera_id = "a";
            out.stamp_ns = t;
            out.skeletons = {person(wrist_dx)};
            tracker.Process(out);
        }
    };
    feed(0, 10);
    ASSERT_EQ(tracker.Tracks().size(), 1u);
    EXPECT_TRUE((*tracker.Tracks()[0].skeleton)[Joint::kLeftWrist].valid);
    feed(2.0, 15);  // 0.5 s of wrist measurements 2 m off: all rejected
    EXPECT_GE(tracker.stats().rejected_joints, 15u);
    ASSERT_EQ(tracker.Tracks().size(), 1u);
    const Skeleton3D& s = *tracker.Tracks()[0].skeleton;
    EXPECT_FALSE(s[Joint::kLeftWrist].valid) << "a joint unmeasured for 0.5 s was reported";
    EXPECT_TRUE(s[Joint::kRightWrist].valid);
    EXPECT_EQ(tracker.stats().failed_joint_filters, 0u);
}

// A person at (x, y): joints stacked up a vertical line, as the tests above.
Skeleton3D PersonAt(double x, double y) {
    Skeleton3D s;
    for (int j = 0; j < kNumJoints; ++j) {
        s.joints[static_cast<std::size_t>(j)].position = {x, y, 0.2 + 0.08 * j};
        s.joints[static_cast<std::size_t>(j)].covariance = 1e-4 * Eigen::Matrix3d::Identity();
        s.joints[static_cast<std::size_t>(j)].valid = true;
    }
    return s;
}

NodeOutput Input(Stamp t, std::vector<Skeleton3D> skeletons) {
    NodeOutput out;
    out.camera_id = "a";
    out.stamp_ns = t;
    out.skeletons = std::move(skeletons);
    return out;
}

// The same joint measured far off, again and again: rejected reinit_after_rejections - 1 times,
// then the joint's filter restarts there (the wrist was lost, not the measurements wrong).
TEST(SkeletonTracker, RepeatedRejectionsRestartTheJointFilter) {
    SkeletonTrackerConfig cfg;
    cfg.reinit_after_rejections = 4;
    SkeletonTracker tracker(cfg);
    Stamp t = 1'000'000'000;
    for (int i = 0; i < 10; ++i, t += 33'000'000) tracker.Process(Input(t, {PersonAt(1, 1)}));
    Skeleton3D moved = PersonAt(1, 1);
    moved[Joint::kLeftWrist].position.x() += 0.6;
    for (int i = 0; i < 3; ++i, t += 33'000'000) tracker.Process(Input(t, {moved}));
    EXPECT_EQ(tracker.stats().rejected_joints, 3u);
    EXPECT_EQ(tracker.stats().reinitialized_joints, 0u);
    tracker.Process(Input(t, {moved}));  // the fourth in a row
    EXPECT_EQ(tracker.stats().reinitialized_joints, 1u);
    ASSERT_EQ(tracker.Tracks().size(), 1u);
    EXPECT_NEAR((*tracker.Tracks()[0].skeleton)[Joint::kLeftWrist].position.x(), 1.6, 1e-6);
    EXPECT_EQ(tracker.stats().rejected_joints, 4u);  // the fourth counts as rejected too
    // Accepted again from then on; a single outlier is rejected without a restart.
    t += 33'000'000;
    tracker.Process(Input(t, {moved}));
    EXPECT_EQ(tracker.stats().rejected_joints, 4u);
    t += 33'000'000;
    tracker.Process(Input(t, {PersonAt(1, 1)}));  // the wrist back where it was: an outlier now
    t += 33'000'000;
    tracker.Process(Input(t, {moved}));
    EXPECT_EQ(tracker.stats().rejected_joints, 5u);
    EXPECT_EQ(tracker.stats().reinitialized_joints, 1u);
}

// A person lying on the floor (every joint below fallen_height_m) is flagged fallen; standing up
// clears it; fallen_height_m 0 turns the flag off.
TEST(SkeletonTracker, APersonOnTheFloorIsFlaggedFallen) {
    auto lying = [](double x, double y) {
        Skeleton3D s = PersonAt(x, y);
        for (int j = 0; j < kNumJoints; ++j) {  // stretched along x, 0.1-0.3 m up
            auto& p = s.joints[static_cast<std::size_t>(j)].position;
            p = {x + 0.09 * j - 0.8, y, 0.1 + 0.01 * j};
        }
        return s;
    };
    for (double height : {0.6, 0.0}) {
        SkeletonTrackerConfig cfg;
        cfg.fallen_height_m = height;
        cfg.min_joints_to_start = 1;
        SkeletonTracker tracker(cfg);
        Stamp t = 1'000'000'000;
        for (int i = 0; i < 10; ++i, t += 33'000'000) tracker.Process(Input(t, {PersonAt(1, 1)}));
        ASSERT_EQ(tracker.Tracks().size(), 1u);
        EXPECT_FALSE(tracker.Tracks()[0].fallen) << "standing";
        SkeletonTracker floor(cfg);
        for (int i = 0; i < 10; ++i, t += 33'000'000) floor.Process(Input(t, {lying(1, 1)}));
        ASSERT_EQ(floor.Tracks().size(), 1u);
        EXPECT_EQ(floor.Tracks()[0].fallen, height > 0) << "lying, fallen_height_m " << height;
    }
}

// A skeleton triangulated from 3 views is confirmed at once; from 2 views, or from a camera
// with depth, it waits for confirm_hits detections.
TEST(SkeletonTracker, ThreeAgreeingViewsConfirmATrackAtOnce) {
    for (std::size_t views : {1u, 2u, 3u}) {
        SkeletonTracker tracker;  // confirm_hits 3, confirm_views 3
        std::vector<std::vector<BearingView>> all(1, std::vector<BearingView>(views));
        NodeOutput out = Input(1'000'000'000, {PersonAt(0, 0)});
        tracker.Process(out, views > 1 ? &all : nullptr);
        EXPECT_EQ(tracker.Tracks().size(), views >= 3 ? 1u : 0u) << views << " views";
    }
    SkeletonTrackerConfig off;
    off.confirm_views = 0;
    SkeletonTracker tracker(off);
    std::vector<std::vector<BearingView>> all(1, std::vector<BearingView>(5));
    tracker.Process(Input(1'000'000'000, {PersonAt(0, 0)}), &all);
    EXPECT_TRUE(tracker.Tracks().empty());
}

// A second track that comes onto the first (one person, a second track started while the first
// was out of the gate) is merged into the older one once their joints lie within merge_distance.
TEST(SkeletonTracker, ATrackOnTopOfAnotherIsMergedIntoTheOlder) {
    SkeletonTrackerConfig cfg;
    cfg.confirm_hits = 1;
    SkeletonTracker tracker(cfg);
    Stamp t = 1'000'000'000;
    tracker.Process(Input(t, {PersonAt(0, 0)}));
    t += 33'000'000;
    tracker.Process(Input(t, {PersonAt(0, 0), PersonAt(1.0, 0)}));  // far enough to start a track
    ASSERT_EQ(tracker.Tracks().size(), 2u);
    const std::int64_t older = tracker.Tracks()[0].id < tracker.Tracks()[1].id ? tracker.Tracks()[0].id
                                                                               : tracker.Tracks()[1].id;
    for (double x = 0.92; x > 0.05; x -= 0.08) {  // the second walks onto the first
        t += 33'000'000;
        tracker.Process(Input(t, {PersonAt(0, 0), PersonAt(x, 0)}));
        if (tracker.stats().tracks_merged > 0) break;
    }
    EXPECT_EQ(tracker.stats().tracks_merged, 1u);
    ASSERT_EQ(tracker.Tracks().size(), 1u);
    EXPECT_EQ(tracker.Tracks()[0].id, older);
    // Two people side by side (0.5 m) are never merged.
    SkeletonTracker two(cfg);
    for (int i = 0; i < 30; ++i) two.Process(Input(1'000'000'000 + i * 33'000'000, {PersonAt(0, 0), PersonAt(0.5, 0)}));
    EXPECT_EQ(two.stats().tracks_merged, 0u);
    EXPECT_EQ(two.Tracks().size(), 2u);
}

// The alpha-beta joint output follows a person walking at constant velocity, like the UKF, and
// is an error when not kept.
TEST(SkeletonTracker, AlphaBetaJointOutputFollowsAWalker) {
    SkeletonTrackerConfig cfg;
    cfg.keep_alpha_beta = true;
    SkeletonTracker tracker(cfg);
    const double v = 1.2;  // m/s along x
    Stamp t = 1'000'000'000;
    for (int i = 0; i < 60; ++i, t += 33'333'333) {
        NodeOutput out;
        out.camera_id = "a";
        out.stamp_ns = t;
        Skeleton3D s;
        for (int j = 0; j < kNumJoints; ++j) {
            s.joints[static_cast<std::size_t>(j)].position = {1 + v * i / 30.0, 1, 0.2 + 0.08 * j};
            s.joints[static_cast<std::size_t>(j)].covariance = 1e-4 * Eigen::Matrix3d::Identity();
            s.joints[static_cast<std::size_t>(j)].valid = true;
        }
        out.skeletons = {s};
        tracker.Process(out);
    }
    TrackOutputOptions ab;
    ab.joints = JointOutput::kAlphaBeta;
    const auto a = tracker.Tracks(ab), u = tracker.Tracks();
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(u.size(), 1u);
    const double truth_x = 1 + v * 59 / 30.0;
    EXPECT_NEAR((*a[0].skeleton)[Joint::kNose].position.x(), truth_x, 0.03);  // converged, no lag
    EXPECT_NEAR((*u[0].skeleton)[Joint::kNose].position.x(), truth_x, 0.03);
    SkeletonTracker plain;
    EXPECT_ERROR_CONTAINS(plain.Tracks(ab), "keep_alpha_beta");
}

// A person who leaves every view and comes back where they left keeps their id.
TEST(SkeletonTracker, ATrackLostAndFoundAgainNearbyKeepsItsId) {
    auto person = [](double x) {
        Skeleton3D s;
        for (int j = 0; j < kNumJoints; ++j) {
            s.joints[static_cast<std::size_t>(j)].position = {x, 1, 0.2 + 0.08 * j};
            s.joints[static_cast<std::size_t>(j)].covariance = 1e-4 * Eigen::Matrix3d::Identity();
            s.joints[static_cast<std::size_t>(j)].valid = true;
        }
        return s;
    };
    for (double reacquire_s : {10.0, 0.0}) {
        SkeletonTrackerConfig cfg;
        cfg.reacquire_timeout_s = reacquire_s;
        SkeletonTracker tracker(cfg);
        auto feed = [&](Stamp t0, double x, int n) {
            for (int i = 0; i < n; ++i) {
                NodeOutput out;
                out.camera_id = "a";
                out.stamp_ns = t0 + i * 33'000'000;
                out.skeletons = {person(x)};
                tracker.Process(out);
            }
        };
        feed(1'000'000'000, 1.0, 10);
        ASSERT_EQ(tracker.Tracks().size(), 1u);
        const auto first = tracker.Tracks()[0].id;
        NodeOutput nobody;  // 4 s with nobody: the track times out
        nobody.camera_id = "a";
        nobody.stamp_ns = 5'000'000'000;
        tracker.Process(nobody);
        EXPECT_EQ(tracker.size(), 0u);
        feed(5'100'000'000, 1.4, 10);  // back 0.4 m from where the track was lost
        ASSERT_EQ(tracker.Tracks().size(), 1u);
        if (reacquire_s > 0) {
            EXPECT_EQ(tracker.Tracks()[0].id, first);
            EXPECT_EQ(tracker.stats().tracks_reacquired, 1u);
            EXPECT_EQ(tracker.lost_size(), 0u);
        } else {
            EXPECT_NE(tracker.Tracks()[0].id, first);
            EXPECT_EQ(tracker.stats().tracks_reacquired, 0u);
        }
    }
}

TEST(ReorderBuffer, ReleasesInStampOrderAndDropsLateAndDuplicateInputs) {
    ReorderBuffer buf(0.1);
    auto out = [](const char* cam, Stamp ms) {
        NodeOutput o;
        o.camera_id = cam;
        o.stamp_ns = ms * 1'000'000;
        return o;
    };
    buf.Push(out("a", 100));
    buf.Push(out("b", 80));   // arrives after a newer one: reordered
    buf.Push(out("a", 100));  // twice: dropped
    buf.Push(out("a", 250));
    const auto ready = buf.PopReady();  // everything at or before 150 ms
    ASSERT_EQ(ready.size(), 2u);
    EXPECT_EQ(ready[0].camera_id, "b");
    EXPECT_EQ(ready[1].camera_id, "a");
    buf.Push(out("c", 90));  // older than what was released: late
    buf.Push(out("a", 200)); // camera a went backwards: late
    EXPECT_EQ(buf.late(), 2u);
    EXPECT_EQ(buf.duplicates(), 1u);
    const auto rest = buf.Flush();
    ASSERT_EQ(rest.size(), 1u);
    EXPECT_EQ(rest[0].stamp_ns, 250'000'000);
}

TEST(Centroid, ChestElseShouldersAndHipsElseAnything) {
    Skeleton3D s;
    EXPECT_FALSE(Centroid(s).has_value());
    s[Joint::kNose] = {{0, 0, 2}, Eigen::Matrix3d::Identity(), 1, true};
    EXPECT_EQ(*Centroid(s), Eigen::Vector3d(0, 0, 2));
    s[Joint::kLeftHip] = {{1, 0, 1}, Eigen::Matrix3d::Identity(), 1, true};
    s[Joint::kRightHip] = {{-1, 0, 1}, Eigen::Matrix3d::Identity(), 1, true};
    EXPECT_EQ(*Centroid(s), Eigen::Vector3d(0, 0, 1));
    s[Joint::kChest] = {{0, 0, 1.4}, Eigen::Matrix3d::Identity(), 1, true};
    EXPECT_EQ(*Centroid(s), Eigen::Vector3d(0, 0, 1.4));
}

}  // namespace
}  // namespace percept::track
