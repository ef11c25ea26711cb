// percept node | master: the camera network as separate processes over DDS (docs/network.md).
// A node runs the camera nodes of `percept run` on some cameras and publishes their outputs and
// its heartbeat; the master subscribes, runs the same Master and writes tracks.jsonl.
#include "Commands.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/Recording.hpp"
#include "percept/io/TrackStream.hpp"
#include "percept/net/Bus.hpp"
#include "percept/pipeline/Master.hpp"
#include "percept/pipeline/Pipeline.hpp"
#include "percept/pipeline/PipelineConfig.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
void OnStop(int) { g_stop = true; }

struct BusFlags {
    int domain = 0;
    std::string partition = "percept";
};

void AddBusFlags(CLI::App* cmd, BusFlags& b) {
    cmd->add_option("--domain", b.domain, "DDS domain id (0..230)")->capture_default_str();
    cmd->add_option("--partition", b.partition, "DDS partition: installations on one LAN use different ones")
        ->capture_default_str();
}

pipeline::PipelineConfig LoadConfig(const std::string& file, const std::string& estimator) {
    pipeline::PipelineConfig c = file.empty() ? pipeline::PipelineConfig{} : pipeline::LoadPipelineConfig(file);
    if (!estimator.empty()) c.estimator = estimator;
    return c;
}

struct NodeFlags {
    BusFlags bus;
    std::string recording, cameras, config, estimator, name;
    bool as_fast = false, quiet = false;
    double wait_s = 10;
};

int RunNode(const NodeFlags& o) {
    io::RecordingReaderOptions ro;
    ro.skip_unreadable = true;
    if (!o.cameras.empty()) {
        std::stringstream in(o.cameras);
        for (std::string id; std::getline(in, id, ',');) ro.cameras.push_back(id);
    }
    io::RecordingReader reader(o.recording, ro);
    for (const auto& id : ro.cameras) {
        if (!reader.network().Find(id)) PERCEPT_THROW("--cameras: recording {} has no camera '{}'", o.recording, id);
    }
    std::vector<std::string> ids = ro.cameras;
    if (ids.empty()) {
        for (const auto& c : reader.network().cameras) ids.push_back(c.id);
    }
    const std::string name = o.name.empty() ? fmt::format("node-{}", ids.front()) : o.name;
    const pipeline::PipelineConfig config = LoadConfig(o.config, o.estimator);
    net::Bus bus({o.bus.domain, o.bus.partition});
    net::Publisher<NodeOutput> outputs(bus);
    net::Publisher<net::NodeStatus> status(bus);
    std::signal(SIGINT, OnStop);
    std::signal(SIGTERM, OnStop);

    // The master first (per-frame outputs are best effort and not kept for late joiners).
    const auto wait_until = Clock::now() + std::chrono::duration<double>(o.wait_s);
    while (outputs.Matched() == 0 && Clock::now() < wait_until && !g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (outputs.Matched() == 0) {
        std::cerr << fmt::format("node {}: no master in domain {} partition '{}' after {} s; publishing anyway\n", name,
                                 o.bus.domain, o.bus.partition, o.wait_s);
    }

    std::atomic<std::uint64_t> published{0}, late{0};
    std::atomic<double> latency_ms{0};
    auto heartbeat = [&](const std::string& message) {
        net::NodeStatus s;
        s.node = name;
        s.cameras = ids;
        s.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
        s.frames = published;
        s.dropped = late;
        s.latency_ms = latency_ms;
        s.message = message;
        status.Publish(s);
    };
    std::atomic<bool> running{true};
    std::thread beats([&] {
        while (running) {
            heartbeat("");
            for (int i = 0; i < 10 && running; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
    });

    // At the recorded speed: each output waits for its stamp's time since the first.
    const Clock::time_point start = Clock::now();
    Stamp first = 0;
    bool have_first = false;
    // "Behind" is two frame periods of the fastest of this node's cameras.
    double rate_hz = 1.0;
    for (const auto& id : ids) rate_hz = std::max(rate_hz, reader.network().Find(id)->rate_hz);
    const double period_s = 1.0 / rate_hz;
    auto sink = [&](NodeOutput out) {
        if (g_stop) return;
        if (!have_first) first = out.stamp_ns, have_first = true;
        const auto due = start + std::chrono::nanoseconds(out.stamp_ns - first);
        const auto now = Clock::now();
        if (!o.as_fast) {
            if (now < due) std::this_thread::sleep_until(due);
            else if (now - due > std::chrono::duration<double>(2 * period_s)) ++late;  // behind the recording
        }
        const auto t0 = Clock::now();
        outputs.Publish(out);
        latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        ++published;
    };
    pipeline::RecordingSource source(reader);
    const pipeline::RunStats stats = pipeline::RunNodes(source, config, sink);
    running = false;
    beats.join();
    heartbeat(g_stop ? "stopped" : "done");
    if (!o.quiet) {
        std::cerr << fmt::format("node {}: {} outputs of {} published ({} frames failed, {} behind the recording)\n", name,
                                 published.load(), fmt::join(ids, ", "), stats.failed_frames, late.load());
    }
    // Let the last samples and the final heartbeat leave before the participant goes.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    return kOk;
}

struct MasterFlags {
    BusFlags bus;
    std::string network, config, estimator, out = "out/master";
    double duration_s = 0, track_rate_hz = 30, idle_s = 0, stale_s = 3;
    bool quiet = false;
};

int RunMaster(const MasterFlags& o) {
    const NetworkInfo network = io::ReadNetworkYaml(o.network);
    const pipeline::PipelineConfig config = LoadConfig(o.config, o.estimator);
    fs::create_directories(o.out);
    io::TrackStreamWriter tracks_file(fs::path(o.out) / "tracks.jsonl");
    net::Bus bus({o.bus.domain, o.bus.partition});
    net::Subscriber<NodeOutput> outputs(bus);
    net::Subscriber<net::NodeStatus> statuses(bus);
    net::Publisher<net::TracksMessage> tracks_out(bus);
    std::signal(SIGINT, OnStop);
    std::signal(SIGTERM, OnStop);

    track::TrackOutputOptions track_options;
    track_options.joints = config.joint_output;
    const Stamp write_period = o.track_rate_hz > 0 ? static_cast<Stamp>(1e9 / o.track_rate_hz) : 0;
    Stamp last_written = 0;
    std::size_t lines = 0, received = 0, unknown = 0;
    const pipeline::Master* master_ptr = nullptr;
    auto on_processed = [&](const NodeOutput& out, const track::SkeletonTracker&) {
        if (lines != 0 && out.stamp_ns - last_written < write_period) return;
        last_written = out.stamp_ns;
        net::TracksMessage msg{out.stamp_ns, master_ptr->Tracks(track_options)};
        tracks_file.Write(out.stamp_ns, out.camera_id, msg.tracks, master_ptr->PeopleTracks(out.stamp_ns));
        tracks_out.Publish(msg);
        ++lines;
    };
    pipeline::Master master(network, config, on_processed);
    master_ptr = &master;

    std::set<std::string> expected, done;
    for (const auto& c : network.cameras) expected.insert(c.id);
    // Each node's last heartbeat, when it came (this clock), and whether it is stale: no
    // heartbeat for --stale seconds without a final "done".
    struct NodeState {
        net::NodeStatus status;
        Clock::time_point heard;
        bool stale = false;
        int stale_events = 0;
    };
    std::map<std::string, NodeState> nodes;
    const Clock::time_point start = Clock::now();
    Clock::time_point last_data = start;
    if (!o.quiet) std::cerr << fmt::format("master: waiting for {} camera(s) in domain {} partition '{}'\n", expected.size(), o.bus.domain, o.bus.partition);
    while (!g_stop) {
        outputs.Wait(std::chrono::milliseconds(100));
        for (NodeOutput& out : outputs.Take(256)) {
            if (!expected.count(out.camera_id)) {
                if (unknown++ == 0) log::Warn("master: outputs of camera '{}', which {} does not hold, are ignored", out.camera_id, o.network);
                continue;
            }
            ++received;
            last_data = Clock::now();
            master.Push(std::move(out));
        }
        for (const auto& s : statuses.Take()) {
            const bool first = !nodes.count(s.node);
            NodeState& n = nodes[s.node];
            if (n.stale) {
                log::Warn("master: node {} is back after {:.1f} s", s.node, std::chrono::duration<double>(Clock::now() - n.heard).count());
                n.stale = false;
            }
            n.status = s;
            n.heard = Clock::now();
            if (first && !o.quiet) std::cerr << fmt::format("master: node {} ({})\n", s.node, fmt::join(s.cameras, ", "));
            if (s.message == "done" || s.message == "stopped") {
                for (const auto& c : s.cameras) done.insert(c);
            }
        }
        for (auto& [name, n] : nodes) {
            const double silent = std::chrono::duration<double>(Clock::now() - n.heard).count();
            if (!n.stale && silent >= o.stale_s && n.status.message != "done" && n.status.message != "stopped") {
                n.stale = true;
                ++n.stale_events;
                log::Warn("master: node {} is stale: no heartbeat for {:.1f} s (cameras {})", name, silent,
                          fmt::join(n.status.cameras, ", "));
            }
        }
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        if (o.duration_s > 0 && elapsed >= o.duration_s) break;
        if (o.idle_s > 0 && received > 0 && std::chrono::duration<double>(Clock::now() - last_data).count() >= o.idle_s) break;
        if (!expected.empty() && done.size() >= expected.size() &&
            std::all_of(expected.begin(), expected.end(), [&](const std::string& id) { return done.count(id) > 0; })) {
            // Every camera's node has finished: take what is still in flight, then stop.
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
            for (NodeOutput& out : outputs.Take(100000)) {
                if (expected.count(out.camera_id)) master.Push(std::move(out)), ++received;
            }
            break;
        }
    }
    master.Finish();
    tracks_file.Close();
    const auto& ms = master.stats();
    nlohmann::json m = {{"received", received}, {"rejected", outputs.rejected()}, {"unknown_camera", unknown},
                        {"track_lines", lines}, {"nodes", nodes.size()}, {"master", {{"processed", ms.processed}, {"late", ms.late}, {"duplicates", ms.duplicates}, {"camera_stops", ms.camera_stops}}}};
    for (const auto& [name, n] : nodes) {
        m["node_status"][name] = {{"cameras", n.status.cameras}, {"frames", n.status.frames}, {"dropped", n.status.dropped},
                                  {"last_message", n.status.message}, {"stale_events", n.stale_events}, {"stale_at_end", n.stale}};
    }
    std::ofstream(fs::path(o.out) / "metrics.json") << m.dump(2) << '\n';
    if (!o.quiet) {
        std::cerr << fmt::format("master: {} outputs from {} node(s), {} rejected; wrote {}\n", received, nodes.size(),
                                 outputs.rejected(), (fs::path(o.out) / "tracks.jsonl").string());
    }
    return kOk;
}

}  // namespace

void AddNodeCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<NodeFlags>();
    CLI::App* cmd = app.add_subcommand("node", "Run camera nodes on a recording's cameras and publish their outputs "
                                               "over DDS to a percept master (docs/network.md).");
    cmd->add_option("--recording", o->recording, "recording folder")->required();
    cmd->add_option("--cameras", o->cameras, "comma-separated camera ids (default: all)");
    cmd->add_option("--config", o->config, "pipeline YAML (the same as the master's)");
    cmd->add_option("--estimator", o->estimator, "2D pose estimator: oracle, movenet or posenet")
        ->check(CLI::IsMember({"oracle", "movenet", "posenet"}));
    cmd->add_option("--name", o->name, "the node's name in heartbeats (default: node-<first camera>)");
    cmd->add_flag("--as-fast", o->as_fast, "as fast as it can (default: at the recorded speed)");
    cmd->add_option("--wait", o->wait_s, "seconds to wait for a master before publishing")->capture_default_str();
    cmd->add_flag("--quiet", o->quiet, "no summary on stderr");
    AddBusFlags(cmd, o->bus);
    cmd->callback([&run, o] { run = [o] { return RunNode(*o); }; });
}

void AddMasterCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<MasterFlags>();
    CLI::App* cmd = app.add_subcommand("master", "Subscribe to camera nodes over DDS, track, publish the tracks and "
                                                 "write tracks.jsonl (docs/network.md).");
    cmd->add_option("--network", o->network, "network.yaml of the cameras")->required();
    cmd->add_option("--config", o->config, "pipeline YAML (the same as the nodes')");
    cmd->add_option("--estimator", o->estimator, "as the nodes' (only for the tracker's settings)")
        ->check(CLI::IsMember({"oracle", "movenet", "posenet"}));
    cmd->add_option("--out", o->out, "output folder")->capture_default_str();
    cmd->add_option("--track-rate", o->track_rate_hz, "tracks.jsonl lines and Tracks messages per second at most")
        ->capture_default_str();
    cmd->add_option("--duration", o->duration_s, "stop after this many seconds (0: when every camera's node is done)")
        ->capture_default_str();
    cmd->add_option("--idle", o->idle_s, "stop when no output came for this many seconds (0: never)")->capture_default_str();
    cmd->add_option("--stale", o->stale_s, "a node without a heartbeat for this many seconds is reported stale")
        ->capture_default_str();
    cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
    AddBusFlags(cmd, o->bus);
    cmd->callback([&run, o] { run = [o] { return RunMaster(*o); }; });
}

}  // namespace percept::apps
