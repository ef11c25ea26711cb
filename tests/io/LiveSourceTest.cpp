#include "percept/io/LiveSource.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

namespace percept::io {
namespace {

// No sensor is attached where the tests run: opening one must fail with a clear message, never
// crash or hang. (With a sensor plugged in, this test is skipped.)
TEST(LiveSource, OpenNI2WithoutADeviceIsAClearError) {
    LiveSourceConfig c;
    if (!OpenNI2Built()) {
        EXPECT_ERROR_CONTAINS(OpenOpenNI2(c), "built without OpenNI2");
        return;
    }
    try {
        auto source = OpenOpenNI2(c);
        GTEST_SKIP() << "an OpenNI2 device is attached: " << source->camera().sensor;
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("OpenNI2"), std::string::npos) << e.what();
    }
    c.uri = "/nonexistent/recording.oni";
    EXPECT_ERROR_CONTAINS(OpenOpenNI2(c), "OpenNI2: opening /nonexistent/recording.oni");
}

}  // namespace
}  // namespace percept::io
