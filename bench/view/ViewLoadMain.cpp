// bench_view_load: does the live viewer slow the master? The in-process load (8 nodes x 30 Hz,
// crowd-8cam) with the viewer's server and 0 pages, then with 100 pages connected and reading
// every state, in the same run (bench/README.md has the latest numbers).
#include "NetLoad.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <iostream>

int main(int argc, char** argv) {
    percept::bench::LoadOptions o;
    o.scenario_dir = PERCEPT_SOURCE_DIR "/config/scenarios";
    o.web_root = PERCEPT_SOURCE_DIR "/web";
    o.seconds = 60;
    int pages = 100;
    CLI::App app("The master's latency with 0 and N viewer pages connected.");
    app.add_option("--seconds", o.seconds, "length of each run")->capture_default_str();
    app.add_option("--pages", pages, "viewer pages in the second run")->capture_default_str();
    app.add_option("--nodes", o.nodes, "camera nodes (the scenario's first N cameras)")->capture_default_str();
    app.add_option("--rate", o.rate_hz, "outputs per second per node")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    try {
        o.viewers = 0;
        const auto none = percept::bench::RunLoad(o, "in-process");
        o.viewers = pages;
        const auto many = percept::bench::RunLoad(o, "in-process");
        std::cout << fmt::format("{} nodes x {:.0f} Hz, {} ({:.1f} people per output, up to {:.0f} tracks), {:.0f} s each, "
                                 "the pages on this machine\n\n",
                                 o.nodes, o.rate_hz, o.scenario, none.people_per_output, none.max_tracks, o.seconds);
        std::cout << fmt::format("| | 0 pages | {} pages |\n|---|---|---|\n", pages);
        auto row = [](const char* name, const std::string& a, const std::string& b) { std::cout << fmt::format("| {} | {} | {} |\n", name, a, b); };
        auto ms = [](double v) { return fmt::format("{:.1f} ms", v); };
        row("master latency p50 (stamp to processed)", ms(none.latency_p50_ms), ms(many.latency_p50_ms));
        row("master latency p99", ms(none.latency_p99_ms), ms(many.latency_p99_ms));
        row("master latency max", ms(none.latency_max_ms), ms(many.latency_max_ms));
        row("outputs sent / processed", fmt::format("{} / {}", none.sent, none.processed), fmt::format("{} / {}", many.sent, many.processed));
        row("master thread CPU (of one core)", fmt::format("{:.0f} %", none.master_cpu_percent), fmt::format("{:.0f} %", many.master_cpu_percent));
        row("states published", fmt::format("{}", none.viewer_states), fmt::format("{}", many.viewer_states));
        row("states sent to pages / skipped (a newer came first)", fmt::format("{} / {}", none.viewer_sent, none.viewer_skipped),
            fmt::format("{} / {}", many.viewer_sent, many.viewer_skipped));
        row("pages connected at the end / dropped", fmt::format("{} / {}", none.viewer_pages, none.viewer_dropped),
            fmt::format("{} / {}", many.viewer_pages, many.viewer_dropped));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_view_load: %s\n", e.what());
        return 1;
    }
    return 0;
}
