// The people tracker: confirmation, stable ids through crossings with asynchronous cameras,
// removal, the gate, and bad detections.
#include "percept/track/PeopleTracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <map>
#include <random>

namespace percept::track {
namespace {

constexpr Stamp kS = 1'000'000'000;

WorldDetection At(double x, double y, double h = 1.75) {
    WorldDetection d;
    d.position = {x, y};
    d.height_m = h;
    d.range_m = 3;
    d.confidence = 1;
    return d;
}

TEST(PeopleTracker, GateIsTheChiSquareQuantile) {
    PeopleTracker t;
    EXPECT_NEAR(t.gate_chi2(), 13.8155, 1e-3);  // 2 dof, p = 0.999
}

TEST(PeopleTracker, ConfirmsAfterNHitsAndRemovesAfterTheTimeout) {
    PeopleTracker t;
    t.Process(kS, {At(1, 1)});
    t.Process(kS + kS / 30, {At(1.01, 1)});
    EXPECT_TRUE(t.Tracks(kS + kS / 30).empty());
    t.Process(kS + 2 * kS / 30, {At(1.02, 1)});
    const auto tracks = t.Tracks(kS + 2 * kS / 30);
    ASSERT_EQ(tracks.size(), 1u);
    EXPECT_EQ(tracks[0].id, 1);
    EXPECT_NEAR(tracks[0].height_m, 1.75, 0.01);
    EXPECT_NEAR(tracks[0].position.x(), 1.02, 0.02);
    // Unseen for longer than report_timeout_s: kept (to re-associate) but not reported.
    t.Process(kS + kS, {});
    EXPECT_TRUE(t.Tracks(kS + kS).empty());
    EXPECT_EQ(t.size(), 1u);
    // Unseen for longer than timeout_s: gone.
    t.Process(kS + 3 * kS, {});
    EXPECT_TRUE(t.Tracks(kS + 3 * kS).empty());
    EXPECT_EQ(t.stats().removed, 1u);
    // A single detection never becomes a track.
    t.Process(kS * 4, {At(3, 3)});
    t.Process(kS * 6, {});
    EXPECT_EQ(t.size(), 0u);
}

TEST(PeopleTracker, KeepsIdsOfTwoPeopleCrossingSeenByAsynchronousCameras) {
    PeopleTracker t;
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0, 0.05);
    // Camera A at 30 Hz, camera B at 25 Hz with an offset; person 1 walks +x, person 2 -x, 0.6 m apart in y.
    std::vector<std::pair<Stamp, int>> events;
    for (int k = 0; k < 300; ++k) events.push_back({kS + k * kS / 30, 0});
    for (int k = 0; k < 250; ++k) events.push_back({kS + 7'000'000 + k * kS / 25, 1});
    std::sort(events.begin(), events.end());
    std::map<std::int64_t, int> id_of_person;
    int switches = 0;
    for (const auto& [stamp, cam] : events) {
        const double s = ToSeconds(stamp - kS);
        const Eigen::Vector2d p1(-4 + 0.8 * s, 0.3), p2(4 - 0.8 * s, -0.3);
        std::vector<WorldDetection> d = {At(p1.x() + n(rng), p1.y() + n(rng)), At(p2.x() + n(rng), p2.y() + n(rng), 1.6)};
        if (cam == 1) std::swap(d[0], d[1]);  // order carries no identity
        t.Process(stamp, d);
        for (const auto& tr : t.Tracks(stamp)) {
            const int person = (tr.position.head<2>() - p1).norm() < (tr.position.head<2>() - p2).norm() ? 1 : 2;
            auto [it, fresh] = id_of_person.try_emplace(tr.id, person);
            if (!fresh && it->second != person) ++switches, it->second = person;
        }
    }
    EXPECT_EQ(switches, 0);
    EXPECT_EQ(t.Tracks(events.back().first).size(), 2u);
    EXPECT_EQ(t.stats().confirmed, 2u);
    for (const auto& tr : t.Tracks(events.back().first)) EXPECT_NEAR(std::abs(tr.velocity.x()), 0.8, 0.15);
}

TEST(PeopleTracker, FarDetectionsStartNewTracksAndNearOnesDoNot) {
    PeopleTracker t;
    for (int k = 0; k < 5; ++k) t.Process(kS + k * kS / 30, {At(0, 0)});
    // Outside the gate but within new_track_min_distance_m: another camera's view, suppressed.
    t.Process(kS + 5 * kS / 30, {At(0, 0), At(0.45, 0)});
    EXPECT_EQ(t.stats().suppressed, 1u);
    for (int k = 6; k < 12; ++k) t.Process(kS + k * kS / 30, {At(0, 0), At(3, 0)});
    EXPECT_EQ(t.Tracks(kS + 11 * kS / 30).size(), 2u);
}

TEST(PeopleTracker, NonFiniteDetectionsAreIgnoredAndStampsGoingBackDoNotBreakIt) {
    PeopleTracker t;
    WorldDetection bad = At(std::nan(""), 0);
    for (int k = 0; k < 5; ++k) t.Process(kS + k * kS / 30, {At(1, 1), bad});
    EXPECT_EQ(t.stats().nonfinite, 5u);
    const auto before = t.Tracks(kS + kS / 5);
    t.Process(kS, {At(1, 1), At(4, 4)});  // older than what was seen: dropped and counted
    EXPECT_EQ(t.stats().late_inputs, 1u);
    EXPECT_EQ(t.stats().late_detections, 2u);
    EXPECT_EQ(t.stats().detections, 10u);  // the late ones never reached the filters
    const auto tracks = t.Tracks(kS + kS / 5);
    ASSERT_EQ(tracks.size(), 1u);
    EXPECT_TRUE(tracks[0].position.allFinite());
    EXPECT_EQ(tracks[0].position, before[0].position);
    t.Process(kS + 4 * kS / 30, {At(1, 1)});  // the same stamp again is not late
    EXPECT_EQ(t.stats().late_inputs, 1u);
}

}  // namespace
}  // namespace percept::track
