#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"
#include "percept/core/Time.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

namespace percept {
namespace {

int Checked(int x) {
    PERCEPT_ENSURE(x > 0, "x must be positive, got {}", x);
    return x;
}

TEST(Error, EnsurePassesAndFailsWithFormattedMessage) {
    EXPECT_EQ(Checked(3), 3);
    EXPECT_ERROR_CONTAINS(Checked(-2), "x must be positive, got -2");
    EXPECT_ERROR_CONTAINS(Checked(-2), "x > 0 failed at ErrorLogTest.cpp");
}

TEST(Error, IsARuntimeError) {
    try {
        PERCEPT_THROW("bad {}", 42);
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "bad 42");
    }
}

TEST(Time, SecondsRoundTrip) {
    EXPECT_EQ(FromSeconds(1.5), 1'500'000'000);
    EXPECT_DOUBLE_EQ(ToSeconds(250'000'000), 0.25);
    EXPECT_EQ(FromSeconds(ToSeconds(123'456'789'012)), 123'456'789'012);
}

TEST(Log, ParsesLevels) {
    EXPECT_EQ(log::ParseLevel("DEBUG"), log::Level::kDebug);
    EXPECT_EQ(log::ParseLevel("warning"), log::Level::kWarn);
    EXPECT_EQ(log::ParseLevel("off"), log::Level::kOff);
    EXPECT_FALSE(log::ParseLevel("loud").has_value());
}

TEST(Log, LevelThresholdFilters) {
    const log::Level saved = log::GetLevel();
    log::SetLevel(log::Level::kWarn);
    EXPECT_FALSE(log::Enabled(log::Level::kInfo));
    EXPECT_TRUE(log::Enabled(log::Level::kError));
    log::SetLevel(log::Level::kOff);
    EXPECT_FALSE(log::Enabled(log::Level::kError));
    log::SetLevel(saved);
}

TEST(Log, RateLimitAllowsFirstThenCountsSuppressed) {
    EXPECT_EQ(log::AllowLimited("test-cause", 3600.0), 0);
    EXPECT_EQ(log::AllowLimited("test-cause", 3600.0), -1);
    EXPECT_EQ(log::AllowLimited("test-cause", 3600.0), -1);
    EXPECT_EQ(log::AllowLimited("other-cause", 3600.0), 0);
    // A zero period lets the next one through and reports what was suppressed.
    EXPECT_EQ(log::AllowLimited("test-cause", 0.0), 2);
}

}  // namespace
}  // namespace percept

namespace percept {
namespace {

// What a message quotes from a file reaches the terminal as one printable line.
TEST(PrintableMessage, EscapesBinaryAndControlBytesKeepsUtf8AndCapsTheLength) {
    EXPECT_EQ(PrintableMessage("plain ± 3.0 °"), "plain ± 3.0 °");
    EXPECT_EQ(PrintableMessage(std::string("a\nb\tc\x01", 6)), "a\\x0ab\\x09c\\x01");
    EXPECT_EQ(PrintableMessage("\xff\xfe x"), "\\xff\\xfe x");
    EXPECT_EQ(PrintableMessage("\xc3("), "\\xc3(");            // a lead byte without its continuation
    EXPECT_EQ(PrintableMessage("\xe0\x80\xaf"), "\\xe0\\x80\\xaf");  // an overlong form
    EXPECT_EQ(PrintableMessage("\xed\xa0\x80"), "\\xed\\xa0\\x80");  // a surrogate
    EXPECT_EQ(PrintableMessage(std::string("nul\0x", 5)), "nul\\x00x");
    const std::string huge(50'000'000, 'x');
    const std::string shown = PrintableMessage(huge, 100);
    EXPECT_EQ(shown, std::string(100, 'x') + "... (49999900 more bytes)");
}

}  // namespace
}  // namespace percept
