// bench_net_load: the network's load test, DDS beside the in-process queue in the same run
// (bench/README.md has the latest numbers). E.g. bench_net_load --seconds 600.
#include "NetLoad.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <random>

int main(int argc, char** argv) {
    percept::bench::LoadOptions o;
    o.scenario_dir = PERCEPT_SOURCE_DIR "/config/scenarios";
    CLI::App app("The camera network under load: N nodes at R Hz into one master, over DDS and in-process.");
    app.add_option("--seconds", o.seconds, "length of each run")->capture_default_str();
    app.add_option("--nodes", o.nodes, "camera nodes (the scenario's first N cameras)")->capture_default_str();
    app.add_option("--rate", o.rate_hz, "outputs per second per node")->capture_default_str();
    app.add_option("--scenario", o.scenario, "scenario (its people and cameras)")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    std::random_device rd;
    o.partition = "load-" + std::to_string(rd());
    try {
        const auto dds = percept::bench::RunLoad(o, "dds");
        const auto base = percept::bench::RunLoad(o, "in-process");
        std::cout << percept::bench::LoadTable(o, dds, base);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_net_load: %s\n", e.what());
        return 1;
    }
    return 0;
}
