// The clock estimator on simulated exchanges: a node clock with an offset and a drift, network
// delays with jitter and an occasional slow path, asymmetric paths (the bound it reports).
#include "percept/net/ClockSync.hpp"
#include "percept/net/Messages.hpp"

#include "percept/core/Transform.hpp"

#include <gtest/gtest.h>

#include <random>

namespace percept::net {
namespace {

// A node whose clock reads master + offset + drift·(master − start).
struct SimulatedNode {
    double offset_ns, drift_ppm;
    Stamp start = 1'700'000'000'000'000'000;
    Stamp Node(Stamp master) const {
        return master + static_cast<Stamp>(offset_ns + drift_ppm * 1e-6 * static_cast<double>(master - start));
    }
};

// Exchanges every `period` seconds for `seconds`, one-way delays 0.2 ms + exponential jitter
// (mean `jitter_ms`), every 10th exchange 40 ms slower one way.
ClockEstimator Exchange(const SimulatedNode& node, double seconds, double period, double jitter_ms, std::uint32_t seed,
                        double asym_ms = 0) {
    std::mt19937 rng(seed);
    std::exponential_distribution<double> jitter(1.0 / std::max(jitter_ms, 1e-6));
    ClockEstimator e;
    for (int i = 0; i * period < seconds; ++i) {
        const Stamp t0 = node.start + static_cast<Stamp>(i * period * 1e9);
        const double up = 0.2 + jitter(rng) + (i % 10 == 9 ? 40 : 0) + asym_ms;
        const double down = 0.2 + jitter(rng);
        const Stamp arrive = t0 + static_cast<Stamp>(up * 1e6);
        const Stamp leave = arrive + 50'000;  // the node takes 50 µs to answer
        const Stamp t3 = leave + static_cast<Stamp>(down * 1e6);
        EXPECT_TRUE(e.Add({t0, node.Node(arrive), node.Node(leave), t3}));
    }
    return e;
}

TEST(ClockSync, FindsAnOffsetOf200MsAndADriftOf50Ppm) {
    for (const double offset_ms : {200.0, -200.0}) {
        const SimulatedNode node{offset_ms * 1e6, 50};
        const ClockEstimator e = Exchange(node, 60, 0.5, 0.3, 1);
        const ClockEstimate& c = e.estimate();
        ASSERT_TRUE(c.valid);
        ASSERT_TRUE(c.drift_estimated);
        const Stamp now = node.start + 60'000'000'000;
        EXPECT_NEAR(c.OffsetAt(now) * 1e-6, offset_ms + 50e-6 * 60'000, 0.1);  // within 0.1 ms
        EXPECT_NEAR(c.drift_ppm, 50, 5);
        EXPECT_LT(c.drift_sigma_ppm, 5);
        EXPECT_LT(c.bound_ms, 0.5);
        // A node stamp maps back onto the master's clock.
        EXPECT_NEAR(static_cast<double>(c.ToMaster(node.Node(now)) - now) * 1e-6, 0.0, 0.1);
        EXPECT_NEAR(static_cast<double>(c.Correct(node.Node(now), now + 20'000'000) - now) * 1e-6, 0.0, 0.1);
    }
}

TEST(ClockSync, OneExchangeGivesAnOffsetWithinItsBound) {
    const SimulatedNode node{-123e6, 0};
    const ClockEstimator e = Exchange(node, 0.4, 0.5, 2.0, 3);
    const ClockEstimate& c = e.estimate();
    ASSERT_TRUE(c.valid);
    EXPECT_FALSE(c.drift_estimated);
    EXPECT_EQ(c.samples, 1u);
    EXPECT_LE(std::abs(c.offset_ns * 1e-6 + 123), c.bound_ms + 1e-9);
}

// A path 3 ms slower one way biases the offset by half of it: what bound_ms admits.
TEST(ClockSync, AnAsymmetricPathIsWithinTheReportedBound) {
    const SimulatedNode node{10e6, 0};
    const ClockEstimator e = Exchange(node, 20, 0.5, 0.1, 5, 3.0);
    const ClockEstimate& c = e.estimate();
    const double error_ms = c.offset_ns * 1e-6 - 10;
    EXPECT_NEAR(error_ms, 1.5, 0.2);
    EXPECT_GE(c.bound_ms, std::abs(error_ms));
}

TEST(ClockSync, ImpossibleExchangesAreRefused) {
    ClockEstimator e;
    EXPECT_FALSE(e.Add({100, 0, 10, 50}));            // received before sent
    EXPECT_FALSE(e.Add({100, 50, 10, 200}));          // answered before received
    EXPECT_FALSE(e.Add({0, 0, 0, 5'000'000'000}));    // a 5 s round trip
    EXPECT_FALSE(e.Add({100, 0, 500, 200}));          // longer inside the node than outside
    EXPECT_EQ(e.refused(), 4u);
    EXPECT_FALSE(e.estimate().valid);
    EXPECT_TRUE(e.Add({100, 1100, 1150, 300}));
    EXPECT_TRUE(e.estimate().valid);
    e.Reset();
    EXPECT_FALSE(e.estimate().valid);
}

TEST(CalibrationFingerprint, ChangesWithTheCalibrationNotTheOrder) {
    CameraInfo a, b;
    a.id = "cam0";
    a.depth = Intrinsics(512, 424, 365, 365, 256, 212);
    a.T_world_cam = MakeTransform(Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond::Identity());
    b = a;
    b.id = "cam1";
    const std::string ab = CalibrationFingerprint({a, b});
    EXPECT_EQ(ab.size(), 16u);
    EXPECT_EQ(ab, CalibrationFingerprint({b, a}));
    CameraInfo moved = b;
    moved.T_world_cam.translation().x() += 0.001;  // a millimetre
    EXPECT_NE(ab, CalibrationFingerprint({a, moved}));
    CameraInfo refocused = b;
    refocused.depth = Intrinsics(512, 424, 366, 365, 256, 212);
    EXPECT_NE(ab, CalibrationFingerprint({a, refocused}));
    EXPECT_NE(ab, CalibrationFingerprint({a}));
}

}  // namespace
}  // namespace percept::net
