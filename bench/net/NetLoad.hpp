#pragma once
// The network's load test (issue 21): N camera nodes at R Hz, each output with the skeletons of
// the people its camera sees (a simulated scenario's ground truth, seen from the camera, with
// noise), into one master, through DDS (each node its own process) or, as the baseline,
// through an in-process queue. Latency from an output's stamp to the end of its processing by
// the master (the Tracks published then include it), the master's CPU, its memory early and
// late in the run, and outputs lost. Used by bench_net_load (minutes) and by a 30 s test.

#include <cstddef>
#include <string>

namespace percept::bench {

struct LoadOptions {
    std::string scenario = "crowd-8cam";  ///< its cameras (the first `nodes`) and people
    std::string scenario_dir;             ///< where to find it (config/scenarios)
    int nodes = 8;
    double rate_hz = 30;
    double seconds = 30;
    std::string partition = "percept-load";
    int domain = 0;
    /// In-process only: -1, no viewer; N >= 0, the live viewer's server in the master with N
    /// pages connected and reading (bench_view_load compares 0 and 100).
    int viewers = -1;
    std::string web_root;  ///< the viewer's page folder (web/)
};

struct LoadResult {
    std::string mode;  ///< "dds" or "in-process"
    std::size_t sent = 0, received = 0, processed = 0, late = 0, tracks_published = 0;
    double latency_p50_ms = 0, latency_p99_ms = 0, latency_max_ms = 0;
    double master_cpu_percent = 0;   ///< the master process (DDS) or the master thread (in-process), of one core
    double rss_early_mb = 0, rss_late_mb = 0;  ///< mean over the first and the last fifth of the run
    double people_per_output = 0;
    std::size_t node_output_bytes = 0, tracks_bytes = 0;  ///< typical CDR payload sizes
    double max_tracks = 0;
    std::size_t viewer_pages = 0, viewer_states = 0, viewer_sent = 0, viewer_skipped = 0, viewer_dropped = 0;
};

/// Runs one mode ("dds" or "in-process"). Throws percept::Error on a setup failure.
LoadResult RunLoad(const LoadOptions& options, const std::string& mode);

/// A Markdown table of the results, side by side.
std::string LoadTable(const LoadOptions& options, const LoadResult& dds, const LoadResult& baseline);

}  // namespace percept::bench
