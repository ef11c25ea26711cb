// The load test's 30 s version (bench_net_load runs it for minutes beside the in-process
// baseline): 8 node processes at 30 Hz with the people of crowd-8cam into one master over DDS
// on loopback. What must hold at any speed: nothing lost, nothing dropped as late, every
// output processed, memory flat. Latency is measured and printed, not judged here (it is the
// benchmark's, bench/README.md).
#include "NetLoad.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <iostream>
#include <random>

namespace percept::bench {
namespace {

TEST(NetLoad, EightNodesAt30HzFor30sLoseNothing) {
    LoadOptions o;
    o.scenario_dir = PERCEPT_SOURCE_DIR "/config/scenarios";
    o.seconds = 30;
    std::random_device rd;
    o.partition = "load-test-" + std::to_string(rd());
    const LoadResult r = RunLoad(o, "dds");
    std::cout << fmt::format("{} sent, {} received, latency p50 {:.1f} ms p99 {:.1f} ms max {:.1f} ms, master CPU {:.0f} %, "
                             "memory {:.1f} -> {:.1f} MB\n",
                             r.sent, r.received, r.latency_p50_ms, r.latency_p99_ms, r.latency_max_ms, r.master_cpu_percent,
                             r.rss_early_mb, r.rss_late_mb);
    EXPECT_GE(r.sent, static_cast<std::size_t>(0.99 * 8 * 30 * 30));
    EXPECT_EQ(r.received, r.sent);
    EXPECT_EQ(r.late, 0u);
    EXPECT_EQ(r.processed, r.received);
    EXPECT_GE(r.max_tracks, 10.0);  // most of the 12 people tracked
    EXPECT_LT(r.rss_late_mb - r.rss_early_mb, 10.0);
}

}  // namespace
}  // namespace percept::bench
