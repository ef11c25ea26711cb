#include "percept/core/Depth.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace percept {
namespace {

TEST(Depth, CountsToMetresMarksZeroAsMissing) {
    DepthImage d(3, 1);
    d(0, 0) = 0;
    d(1, 0) = 1500;
    d(2, 0) = 65535;
    DepthImageF m;
    DepthToMetres(d.View(), 0.001, m);
    EXPECT_TRUE(std::isnan(m(0, 0)));
    EXPECT_FLOAT_EQ(m(1, 0), 1.5f);
    EXPECT_FLOAT_EQ(m(2, 0), 65.535f);
}

TEST(Depth, NanNegativeInfiniteAndTooFarBecomeMissingAndAreCounted) {
    DepthImageF m(7, 1);
    m(0, 0) = std::numeric_limits<float>::quiet_NaN();
    m(1, 0) = -0.5f;
    m(2, 0) = 0.0f;
    m(3, 0) = std::numeric_limits<float>::infinity();
    m(4, 0) = 70.0f;      // beyond 65.535 m at 1 mm
    m(5, 0) = 2.0004f;    // rounds to 2000 mm
    m(6, 0) = 0.0002f;    // positive but below one count: kept as the smallest depth
    DepthImage d;
    const DepthConversionStats s = MetresToDepth(m.View(), 0.001, d);
    EXPECT_EQ(s.invalid, 4u);
    EXPECT_EQ(s.out_of_range, 1u);
    for (int x = 0; x < 5; ++x) EXPECT_EQ(d(x, 0), 0) << x;
    EXPECT_EQ(d(5, 0), 2000);
    EXPECT_EQ(d(6, 0), 1);
}

TEST(Depth, RoundTripIsExactForEveryCount) {
    DepthImage d(65536, 1);
    for (int i = 0; i < 65536; ++i) d(i, 0) = static_cast<std::uint16_t>(i);
    DepthImageF m;
    DepthToMetres(d.View(), 0.001, m);
    DepthImage back;
    const auto s = MetresToDepth(m.View(), 0.001, back);
    EXPECT_EQ(back, d);
    EXPECT_EQ(s.invalid, 1u);  // the zero
}

TEST(Depth, RejectsBadUnits) {
    DepthImage d(1, 1);
    DepthImageF m;
    EXPECT_ERROR_CONTAINS(DepthToMetres(d.View(), 0.0, m), "depth unit must be > 0");
    EXPECT_ERROR_CONTAINS(MetresToDepth(m.View(), NAN, d), "depth unit must be > 0");
}

}  // namespace
}  // namespace percept
