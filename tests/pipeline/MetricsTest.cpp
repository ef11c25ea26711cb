// The evaluation's metrics on hand-made cases where the right answer is known.
#include "percept/eval/Metrics.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace percept::eval {
namespace {

constexpr Stamp kSecond = 1'000'000'000;

Skeleton3D At(double x, double y) {
    Skeleton3D s;
    for (auto& j : s.joints) {
        j.position = {x, y, 1.3};
        j.valid = true;
    }
    return s;
}

PersonTruth Person(std::int64_t id, double x, double y) {
    PersonTruth p;
    p.id = id;
    p.skeleton = At(x, y);
    return p;
}

Track TrackAt(std::int64_t id, double x, double y) {
    Track t;
    t.id = id;
    t.skeleton = At(x, y);
    return t;
}

struct Scene {
    GroundTruthFrame world;
    TruthInstant instant;
    Scene(Stamp t, std::vector<PersonTruth> people) {
        world.stamp_ns = t;
        world.people = std::move(people);
        instant.world = &world;
        for (const auto& p : world.people) instant.visible.insert(p.id);
    }
};

TEST(ClearMot, CountsMatchesMissesFalsePositivesAndSwitches) {
    PoseEvaluator ev;
    {
        Scene s(kSecond, {Person(1, 0, 0), Person(2, 3, 0)});
        ev.Add({TrackAt(10, 0.1, 0), TrackAt(11, 3, 0)}, s.instant);  // both matched, 0.1 m off
    }
    {
        Scene s(kSecond + kSecond / 10, {Person(1, 0, 0), Person(2, 3, 0)});
        ev.Add({TrackAt(12, 0, 0), TrackAt(13, 6, 0)}, s.instant);  // person 1 switches; 2 missed; 13 false
    }
    {
        Scene s(kSecond + kSecond / 5, {Person(1, 0, 0), Person(2, 3, 0)});
        s.instant.visible.erase(2);  // nobody sees person 2: a track there is "don't care"
        ev.Add({TrackAt(12, 0, 0), TrackAt(14, 3, 0)}, s.instant);
    }
    const ClearMot& m = ev.mot();
    EXPECT_EQ(m.frames, 3u);
    EXPECT_EQ(m.ground_truth, 5u);
    EXPECT_EQ(m.matches, 4u);
    EXPECT_EQ(m.misses, 1u);
    EXPECT_EQ(m.false_positives, 1u);
    EXPECT_EQ(m.id_switches, 1u);
    EXPECT_EQ(m.id_switches_after_absence, 0u);
    EXPECT_NEAR(m.Mota(), 1.0 - 3.0 / 5.0, 1e-12);
    EXPECT_NEAR(m.MotpM(), 0.1 / 4, 1e-12);
    EXPECT_NEAR(ev.mpjpe_m().all.mean, 0.1 / 4, 1e-12);  // per joint, over the matched pairs
}

TEST(ClearMot, ASwitchAfterALongAbsenceIsCountedApart) {
    PoseEvaluator ev;  // reentry_gap_s = 1.5
    Scene a(kSecond, {Person(1, 0, 0)});
    ev.Add({TrackAt(1, 0, 0)}, a.instant);
    Scene b(4 * kSecond, {Person(1, 0, 0)});
    ev.Add({TrackAt(2, 0, 0)}, b.instant);
    EXPECT_EQ(ev.mot().id_switches, 1u);
    EXPECT_EQ(ev.mot().id_switches_after_absence, 1u);
}

// The worked example of py-motmetrics (cheind/py-motmetrics, Readme "Usage"), a reference
// CLEAR MOT implementation: three frames of two objects, hypotheses 1, 2, 3, given distances
// (NaN there: never the same, here infinity). Its published result: over the three frames
// MOTA 0.5, MOTP 0.34, 1 false positive, 1 miss, 1 switch; over the first two MOTA 0.5, MOTP
// 0.166667, no switch. In frame 3 object 1 keeps hypothesis 1 (0.6 is inside the threshold)
// although the pair (1, 3) costs less: CLEAR MOT continues last frame's correspondences.
TEST(ClearMot, ReproducesTheReferenceImplementationsWorkedExample) {
    const double never = std::numeric_limits<double>::infinity();
    const std::vector<std::vector<std::vector<double>>> distances = {
        {{0.1, never, 0.3}, {0.5, 0.2, 0.3}},
        {{0.2}, {0.4}},
        {{0.6, 0.2}, {0.1, 0.6}},
    };
    const std::vector<std::vector<std::int64_t>> hypotheses = {{1, 2, 3}, {1}, {1, 3}};
    EvalConfig config;
    config.match_threshold_m = 1.0;  // py-motmetrics pairs any finite distance
    MotAccumulator acc(config);
    const std::vector<std::int64_t> objects = {1, 2};
    std::vector<std::vector<int>> matched;
    ClearMot after_two;
    for (std::size_t f = 0; f < distances.size(); ++f) {
        const auto& d = distances[f];
        matched.push_back(acc.Add(static_cast<Stamp>(f) * kSecond, objects, {true, true}, hypotheses[f],
                                  [&](std::size_t i, std::size_t k) { return d[i][k]; }));
        if (f == 1) after_two = acc.mot();
    }
    EXPECT_EQ(after_two.frames, 2u);
    EXPECT_EQ(after_two.false_positives, 1u);
    EXPECT_EQ(after_two.misses, 1u);
    EXPECT_EQ(after_two.id_switches, 0u);
    EXPECT_DOUBLE_EQ(after_two.Mota(), 0.5);
    EXPECT_NEAR(after_two.MotpM(), 0.166667, 1e-6);

    const ClearMot& mot = acc.mot();
    EXPECT_EQ(mot.frames, 3u);
    EXPECT_EQ(mot.ground_truth, 6u);
    EXPECT_EQ(mot.matches, 5u);
    EXPECT_EQ(mot.false_positives, 1u);
    EXPECT_EQ(mot.misses, 1u);
    EXPECT_EQ(mot.id_switches, 1u);
    EXPECT_DOUBLE_EQ(mot.Mota(), 0.5);
    EXPECT_NEAR(mot.MotpM(), 0.34, 1e-12);
    // The events: frame 1 matches 1-1, 2-2 (3 is the false positive); frame 2 matches 1-1 and
    // misses 2; frame 3 keeps 1-1 and switches 2 to 3.
    EXPECT_EQ(matched[0], (std::vector<int>{0, 1}));
    EXPECT_EQ(matched[1], (std::vector<int>{0, -1}));
    EXPECT_EQ(matched[2], (std::vector<int>{0, 1}));
}

TEST(ReprojectionError, IsThePixelDistanceOnTheReferenceCamera) {
    CameraInfo cam;
    cam.id = "ref";
    cam.depth = Intrinsics(640, 480, 500, 500, 320, 240);
    CameraTruthFrame ref;
    PersonProjection pp;
    pp.id = 1;
    for (auto& j : pp.joints) {
        j.pixel = {320 + 5, 240};  // the truth is 5 px right of where the track projects
        j.state = JointProjection::kVisible;
    }
    ref.people.push_back(pp);
    Scene s(kSecond, {Person(1, 0, 0)});
    s.instant.reference = &ref;
    s.instant.reference_camera = &cam;
    // The camera 2 m in front of the person, looking along +y... simpler: world = camera
    // frame moved 2 m back along z, so the track at (0, 0, 1.3) projects onto the centre.
    s.instant.T_world_reference = Isometry3d::Identity();
    s.instant.T_world_reference.translation() = Eigen::Vector3d(0, 0, -0.7);
    PoseEvaluator ev;
    ev.Add({TrackAt(1, 0, 0)}, s.instant);
    EXPECT_NEAR(ev.reprojection_px().all.mean, 5.0, 1e-9);
    EXPECT_EQ(ev.reprojection_px().all.n, static_cast<std::size_t>(kNumJoints));
}

TEST(TruthLog, FindsTheReferenceFrameAndWhatTheCamerasSaw) {
    TruthLog log("ref", 1, /*keep_s=*/2.0);
    auto frame = [](std::int64_t index, Stamp t, std::vector<std::int64_t> ids) {
        CameraTruthFrame f;
        f.index = index;
        f.stamp_ns = t;
        f.true_ns = t;
        for (auto id : ids) {
            PersonProjection p;
            p.id = id;
            p.joints[0].state = JointProjection::kVisible;
            f.people.push_back(p);
        }
        return f;
    };
    log.Add("ref", frame(0, kSecond, {1}));
    log.Add("other", frame(0, kSecond - 10'000'000, {2}));
    log.Add("other", frame(1, kSecond + 20'000'000, {3}));  // after the reference frame: not used
    const auto e = log.Find(0, kSecond, nullptr);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->visible, (std::set<std::int64_t>{1, 2}));
    const std::set<std::string> only_ref{"ref"};
    EXPECT_EQ(log.Find(0, kSecond, &only_ref)->visible, (std::set<std::int64_t>{1}));
    EXPECT_FALSE(log.Find(7, kSecond, nullptr));
    // Old entries are forgotten after keep_s: memory stays bounded in long runs.
    log.Add("ref", frame(1, 10 * kSecond, {1}));
    EXPECT_FALSE(log.Find(0, kSecond, nullptr));
    EXPECT_TRUE(log.Find(1, 10 * kSecond, nullptr));
}

}  // namespace
}  // namespace percept::eval
