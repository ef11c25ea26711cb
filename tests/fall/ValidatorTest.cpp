#include "percept/fall/MapVerifier.hpp"
#include "percept/fall/MultiViewValidator.hpp"
#include "percept/io/OccupancyMapIo.hpp"

#include "TestSupport.hpp"

#include <atomic>
#include <fstream>

namespace percept::fall {
namespace {

constexpr Stamp kS = kNanosPerSecond;

FallDetection At(double x, double y, double t_s) { return {Eigen::Vector3d(x, y, 0), FromSeconds(t_s), 1.f}; }

TEST(MultiViewValidator, ConfirmsAFrequentClusterOnceAndAbsorbsLaterDetections) {
    MultiViewValidator v;
    for (int i = 0; i < 8; ++i) v.Add(At(2.0 + 0.05 * (i % 3), 3.0, 1.0 + 0.3 * i));  // 8 in 2.1 s
    const auto found = v.Validate(10 * kS);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_NEAR(found[0].location.x(), 2.05, 0.03);
    EXPECT_EQ(found[0].detections, 8);
    EXPECT_GE(found[0].rate_hz, 1.0);
    for (int i = 0; i < 10; ++i) v.Add(At(2.2 + 1.2 * (i % 2), 3.1, 12 + 0.2 * i));  // legs, head
    EXPECT_TRUE(v.Validate(20 * kS).empty());
    EXPECT_EQ(v.absorbed(), 10u);
    // Somebody else 2 m away is reported.
    for (int i = 0; i < 6; ++i) v.Add(At(4.1, 3.0, 21 + 0.2 * i));
    EXPECT_EQ(v.Validate(30 * kS).size(), 1u);
    EXPECT_EQ(v.confirmed().size(), 2u);
}

TEST(MultiViewValidator, TwoClustersOfOnePersonAreReportedOnce) {
    MultiViewValidator v;
    // The legs seen from one side, the whole body from another: members 1.05 m apart, so
    // Eq. 6.2 makes two clusters; their means (3.3 and 4.15) are 0.85 m apart.
    for (int i = 0; i < 6; ++i) v.Add(At(3.0 + 0.6 * (i % 2), 6.0, 1 + 0.2 * i));
    for (int i = 0; i < 6; ++i) v.Add(At(4.05 + 0.2 * (i % 2), 6.0, 1.1 + 0.2 * i));
    EXPECT_EQ(v.open_clusters(), 2u);
    EXPECT_EQ(v.Validate(10 * kS).size(), 1u);
    EXPECT_EQ(v.confirmed().size(), 1u);
    EXPECT_EQ(v.absorbed(), 6u);
    EXPECT_EQ(v.open_clusters(), 0u);
}

TEST(MultiViewValidator, RareOrFewDetectionsAreNotConfirmed) {
    MultiViewValidator v;
    for (int i = 0; i < 6; ++i) v.Add(At(1, 1, 5.0 * i));  // 6 detections over 25 s: 0.24 Hz
    for (int i = 0; i < 4; ++i) v.Add(At(5, 5, 1 + 0.1 * i));  // 4 at 10 Hz: too few
    EXPECT_TRUE(v.Validate(30 * kS).empty());
    EXPECT_EQ(v.open_clusters(), 2u);
}

TEST(MultiViewValidator, DetectionsOlderThanSixtySecondsAreDropped) {
    MultiViewValidator v;
    for (int i = 0; i < 4; ++i) v.Add(At(1, 1, 0.2 * i));
    EXPECT_TRUE(v.Validate(10 * kS).empty());
    // Four more 70 s later: the old four are gone, so still fewer than five.
    for (int i = 0; i < 4; ++i) v.Add(At(1, 1, 70 + 0.2 * i));
    EXPECT_TRUE(v.Validate(80 * kS).empty());
    EXPECT_EQ(v.dropped_old(), 4u);
    v.Add(At(1, 1, 71));
    EXPECT_EQ(v.Validate(90 * kS).size(), 1u);
}

TEST(MultiViewValidator, ClustersFollowEquationSixTwoAndBadInputIsIgnored) {
    MultiViewValidator v;
    v.Add(At(0, 0, 1));
    v.Add(At(0.9, 0, 1.1));  // within 1 m of the first
    v.Add(At(1.8, 0, 1.2));  // 1.8 m from the first: another cluster
    EXPECT_EQ(v.open_clusters(), 2u);
    v.Add({Eigen::Vector3d(NAN, 0, 0), FromSeconds(1.3), 1.f});
    EXPECT_EQ(v.invalid(), 1u);
    // The same detection twice (a message repeated) counts twice but cannot make a rate alone.
    v.Add(At(5, 5, 2));
    v.Add(At(5, 5, 2));
    EXPECT_TRUE(v.Validate(10 * kS).empty());
    ValidatorConfig bad;
    bad.min_rate_hz = 0;
    EXPECT_THROW(MultiViewValidator{bad}, Error);
}

TEST(ValidatorThread, ValidatesPeriodicallyOnItsOwnThread) {
    std::atomic<Stamp> now{0};
    std::atomic<int> reported{0};
    ValidatorConfig cfg;
    cfg.period_s = 0.01;
    ValidatorThread t(cfg, [&](const ConfirmedFall&) { ++reported; }, [&] { return now.load(); });
    for (int i = 0; i < 6; ++i) t.Add(At(3, 3, 0.1 * i));
    now = FromSeconds(1.0);
    for (int i = 0; i < 200 && reported == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_EQ(reported.load(), 1);
    t.Stop();
    EXPECT_EQ(t.Confirmed().size(), 1u);
}

TEST(MapVerifier, RealMapLoadsAndRejectsUnknownOccupiedAndOutside) {
    const auto dir = test::SharedData("map_willow_turtlebot");
    if (!dir) GTEST_SKIP() << "../shared/data/map_willow_turtlebot not found";
    const OccupancyGrid map = io::ReadOccupancyMap(*dir / "willow-2010-02-18-0.10.yaml");
    ASSERT_EQ(map.width(), 566);
    ASSERT_EQ(map.height(), 608);
    EXPECT_DOUBLE_EQ(map.resolution_m(), 0.1);
    const MapVerifier v(map);
    // Find one cell of each kind and check the verdicts at their centres.
    int free = 0, occ = 0, unk = 0, n_free = 0, n_occ = 0, n_unk = 0;
    for (int y = 0; y < map.height(); ++y)
        for (int x = 0; x < map.width(); ++x) {
            const std::int8_t c = map.at(x, y);
            const Eigen::Vector2d p = map.CellCenter(x, y);
            const MapVerdict got = v.Check(Eigen::Vector3d(p.x(), p.y(), 0));
            if (c < 0) unk += got == MapVerdict::kUnknown, ++n_unk;
            else if (c >= 30) occ += got == MapVerdict::kOccupied, ++n_occ;
            else free += got == MapVerdict::kFree, ++n_free;
        }
    EXPECT_EQ(free, n_free);
    EXPECT_EQ(occ, n_occ);
    EXPECT_EQ(unk, n_unk);
    EXPECT_GT(n_free, 80000);  // SOURCES.md: 88,758 free and 224,526 unknown pixels
    EXPECT_GT(n_occ, 300);
    EXPECT_GT(n_unk, 200000);
    // A detection 2 m ahead of a robot standing in a free cell, through its pose.
    Eigen::Vector2d free_cell(-1, -1);
    for (int y = 0; y < map.height() && free_cell.x() < 0; ++y)
        for (int x = 0; x < map.width() - 30; ++x)
            if (map.at(x, y) == 0 && map.at(x + 20, y) == 0) {
                free_cell = map.CellCenter(x, y);
                break;
            }
    ASSERT_GE(free_cell.x(), 0);
    Isometry3d T_map_base = Isometry3d::Identity();
    T_map_base.translation() = Eigen::Vector3d(free_cell.x(), free_cell.y(), 0);
    EXPECT_EQ(v.Check(T_map_base, Eigen::Vector3d(2.0, 0, 0)), MapVerdict::kFree);
    // A robot pose outside the map.
    T_map_base.translation() = Eigen::Vector3d(-100, 500, 0);
    EXPECT_EQ(v.Check(T_map_base, Eigen::Vector3d(2.0, 0, 0)), MapVerdict::kOutside);
    EXPECT_EQ(v.Check(Eigen::Vector3d(NAN, 0, 0)), MapVerdict::kOutside);
    // The robot's map server says 0.05 m per cell: this file is the wrong map.
    MapVerifierConfig c;
    c.expected_resolution_m = 0.05;
    EXPECT_THROW(MapVerifier(map, c), Error);
    c.expected_resolution_m = 0.1;
    EXPECT_NO_THROW(MapVerifier(map, c));
}

TEST(MapVerifier, MalformedMapsAndEmptyMapsGiveErrors) {
    test::TempDir dir;
    OccupancyGrid g(4, 4, 0.1, Eigen::Vector3d::Zero());
    io::WriteOccupancyMap(dir / "m.yaml", g);
    EXPECT_NO_THROW(io::ReadOccupancyMap(dir / "m.yaml"));
    for (const char* res : {"0", "-0.1", "nan", "abc"}) {
        std::ofstream(dir / "bad.yaml") << "image: m.pgm\nresolution: " << res
                                        << "\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
        EXPECT_THROW(io::ReadOccupancyMap(dir / "bad.yaml"), Error) << res;
    }
    EXPECT_THROW(MapVerifier{OccupancyGrid()}, Error);
    MapVerifierConfig c;
    c.occupied_threshold = 1.5;
    EXPECT_THROW(MapVerifier(g, c), Error);
}

}  // namespace
}  // namespace percept::fall
