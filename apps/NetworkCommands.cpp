// percept node | master: the camera network as separate processes over DDS (docs/network.md).
// A node runs the camera nodes of `percept run` on some cameras and publishes their outputs and
// its heartbeat; the master subscribes, runs the same Master and writes tracks.jsonl.
#include "Commands.hpp"
#include "Paths.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"
#include "percept/eval/SimSource.hpp"
#include "percept/sim/Simulator.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/LiveSource.hpp"
#include "percept/io/Recording.hpp"
#include "percept/io/TrackStream.hpp"
#include "percept/net/Bus.hpp"
#include "percept/net/ClockService.hpp"
#include "percept/net/Faults.hpp"
#include "percept/net/UdpStream.hpp"
#include "percept/pipeline/Master.hpp"
#include "percept/pipeline/Pipeline.hpp"
#include "percept/pipeline/PipelineConfig.hpp"
#include "percept/view/ViewServer.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <chrono>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <random>
#include <deque>
#include <optional>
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
    if (c.depth_fuse)
        PERCEPT_THROW("{}: skeleton.fuse runs in one-process runs (percept demo, percept run): nodes do not send "
                      "person clouds over the network; set fuse: false (nodes then send single-view depth skeletons)",
                      file);
    return c;
}

struct NodeFlags {
    BusFlags bus;
    std::string recording, scenario, cameras, config, estimator, name;
    std::string live, uri, network;  // a live sensor (openni2), its device URI, the calibrated network.yaml
    double duration_s = 0;
    bool as_fast = false, quiet = false;
    double wait_s = 10;
    double clock_offset_ms = 0, clock_drift_ppm = 0;  // a wrong clock, for tests
    double start_at = 0;                              // epoch seconds; 0: now
};

// A live sensor as the camera nodes' source: a reader thread takes every frame from the device
// and keeps only the newest, so that a node that cannot keep up drops frames (counted) rather
// than falling behind; each frame is stamped with the node's clock when it arrives (OpenNI2's
// own stamps count from the device's start) and given the calibrated camera and pose.
class LiveFrames final : public pipeline::FrameSource {
public:
    LiveFrames(std::unique_ptr<io::FrameSource> device, const CameraInfo& calibrated, net::ClockFn clock)
        : device_(std::move(device)), clock_(std::move(clock)) {
        network_.cameras.push_back(calibrated);
        camera_ = std::make_shared<const CameraInfo>(calibrated);
        reader_ = std::thread([this] { Read(); });
    }
    ~LiveFrames() override {
        stop_ = true;
        ready_.notify_all();
        if (reader_.joinable()) reader_.join();
    }
    const NetworkInfo& network() const override { return network_; }
    std::optional<Ticket> Next() override {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [&] { return newest_.has_value() || stop_ || g_stop || !error_.empty(); });
        if (!error_.empty()) PERCEPT_THROW("{}", error_);
        if (!newest_ || g_stop) return std::nullopt;
        Ticket t;
        t.camera = 0;
        t.index = newest_->index;
        pipeline::SourceFrame sf;
        sf.frame = std::move(*newest_);
        newest_.reset();
        t.ready = std::move(sf);
        return t;
    }
    void Load(Ticket& ticket, pipeline::SourceFrame& out) const override { out = std::move(*ticket.ready); }
    std::size_t FrameCount() const override { return 0; }  // unknown: live
    std::uint64_t dropped() const { return dropped_; }

private:
    void Read() {
        std::int64_t index = 0;
        auto silent_since = Clock::now();
        while (!stop_ && !g_stop) {
            try {
                auto f = device_->Next(200);
                if (!f) {
                    if (Clock::now() - silent_since > std::chrono::seconds(3))
                        log::WarnLimited("live-silent", 5.0, "node: camera {} sent no frame for 3 s", camera_->id);
                    continue;
                }
                silent_since = Clock::now();
                f->stamp_ns = clock_();
                f->camera = camera_;
                f->camera_id = camera_->id;
                f->T_world_cam = camera_->T_world_cam;
                f->index = index++;
                std::lock_guard<std::mutex> lock(mutex_);
                if (newest_) ++dropped_;
                newest_ = std::move(*f);
                ready_.notify_one();
            } catch (const std::exception& e) {
                std::lock_guard<std::mutex> lock(mutex_);
                error_ = fmt::format("camera {}: {}", camera_->id, e.what());
                ready_.notify_one();
                return;
            }
        }
        ready_.notify_all();
    }
    std::unique_ptr<io::FrameSource> device_;
    net::ClockFn clock_;
    NetworkInfo network_;
    std::shared_ptr<const CameraInfo> camera_;
    std::mutex mutex_;
    std::condition_variable ready_;
    std::optional<Frame> newest_;
    std::string error_;
    std::atomic<bool> stop_{false};
    std::atomic<std::uint64_t> dropped_{0};
    std::thread reader_;
};

std::vector<std::string> SplitIds(const std::string& text) {
    std::vector<std::string> ids;
    std::stringstream in(text);
    for (std::string id; std::getline(in, id, ',');) ids.push_back(id);
    return ids;
}

// A node's frames: a live sensor, a recording (its cameras chosen by the reader) or the
// simulator (its cameras chosen by a subset source); `first` is the stamp the replay's clock
// starts from. Filled in place (the sources refer to each other) by OpenNodeFrames.
struct NodeFrames {
    std::optional<io::RecordingReader> reader;
    std::optional<sim::Simulator> simulator;
    std::optional<pipeline::RecordingSource> recording_source;
    std::optional<eval::SimSource> sim_source;
    std::optional<pipeline::CameraSubsetSource> subset;
    std::optional<LiveFrames> live;
    pipeline::FrameSource* source = nullptr;
    std::vector<std::string> ids;
    Stamp first = 0;

    NodeFrames() = default;
    NodeFrames(const NodeFrames&) = delete;
    NodeFrames& operator=(const NodeFrames&) = delete;
};

// A live sensor: its calibration (intrinsics and pose) from --network, as the master's.
void OpenLive(const NodeFlags& o, const net::ClockFn& node_clock, NodeFrames& f) {
    if (o.network.empty()) PERCEPT_THROW("--live needs --network (the calibrated network.yaml, as the master's)");
    if (f.ids.size() != 1) PERCEPT_THROW("--live runs one camera: give its id with --cameras");
    const NetworkInfo network = io::ReadNetworkYaml(o.network);
    const CameraInfo* calibrated = network.Find(f.ids.front());
    if (!calibrated) PERCEPT_THROW("--cameras: {} has no camera '{}'", o.network, f.ids.front());
    io::LiveSourceConfig lc;
    lc.uri = o.uri;
    lc.camera_id = calibrated->id;
    lc.fps = static_cast<int>(std::lround(calibrated->rate_hz));
    lc.color = calibrated->has_color;
    if (calibrated->depth) lc.width = calibrated->depth->width(), lc.height = calibrated->depth->height();
    f.live.emplace(io::OpenOpenNI2(lc), *calibrated, node_clock);
    f.source = &*f.live;
}

void OpenRecording(const NodeFlags& o, NodeFrames& f) {
    io::RecordingReaderOptions ro;
    ro.skip_unreadable = true;
    ro.cameras = f.ids;
    f.reader.emplace(o.recording, ro);
    for (const auto& id : f.ids)
        if (!f.reader->network().Find(id)) PERCEPT_THROW("--cameras: recording {} has no camera '{}'", o.recording, id);
    if (f.ids.empty())
        for (const auto& c : f.reader->network().cameras) f.ids.push_back(c.id);
    // Over all of the recording's cameras, so that the nodes of one recording agree.
    f.first = io::RecordingReader(o.recording).FirstStamp();
    f.recording_source.emplace(*f.reader);
    f.source = &*f.recording_source;
}

void OpenScenario(const NodeFlags& o, NodeFrames& f) {
    sim::Scenario scenario = sim::LoadScenario(FindScenario(o.scenario));
    if (o.duration_s > 0) scenario.duration_s = std::min(scenario.duration_s, o.duration_s);
    sim::SimOptions so;
    so.labels = false;
    f.simulator.emplace(std::move(scenario), so);
    const NetworkInfo& network = f.simulator->network();
    for (const auto& id : f.ids)
        if (!network.Find(id)) PERCEPT_THROW("--cameras: scenario {} has no camera '{}'", o.scenario, id);
    if (f.ids.empty())
        for (const auto& c : network.cameras) f.ids.push_back(c.id);
    std::size_t count = 0;
    std::set<std::size_t> mine;
    for (std::size_t i = 0; i < network.cameras.size(); ++i)
        if (std::find(f.ids.begin(), f.ids.end(), network.cameras[i].id) != f.ids.end()) mine.insert(i);
    while (const auto c = f.simulator->NextCapture()) count += mine.count(c->camera);
    f.simulator->Rewind();
    f.first = sim::kEpochNs;
    f.sim_source.emplace(*f.simulator);
    f.subset.emplace(*f.sim_source, f.ids, count);
    f.source = &*f.subset;
}

// The node's heartbeat, twice a second from its own thread (joined when it goes, also when the
// run ends in an error), with the master's calibration checked against this node's cameras so
// that a node with the wrong network.yaml says so itself (the master refuses its outputs).
class NodeHeartbeat {
public:
    NodeHeartbeat(net::Bus& bus, std::string name, std::vector<std::string> ids, std::vector<CameraInfo> cameras,
                  net::ClockFn clock)
        : status_(bus),
          master_calibration_(bus),
          name_(std::move(name)),
          ids_(std::move(ids)),
          cameras_(std::move(cameras)),
          calibration_(net::CalibrationFingerprint(cameras_)),
          clock_(std::move(clock)),
          started_ns_(clock_()) {}
    ~NodeHeartbeat() { Stop(); }
    NodeHeartbeat(const NodeHeartbeat&) = delete;
    NodeHeartbeat& operator=(const NodeHeartbeat&) = delete;

    void Start() {
        thread_ = std::thread([this] {
            while (running_) {
                CheckCalibration();
                Send(problem_);
                for (int i = 0; i < 5 && running_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
        });
    }
    void Stop() {
        running_ = false;
        if (thread_.joinable()) thread_.join();
    }
    void Send(const std::string& message) {
        net::NodeStatus s;
        s.node = name_;
        s.cameras = ids_;
        s.stamp_ns = clock_();
        s.started_ns = started_ns_;
        s.calibration = calibration_;
        s.frames = published;
        s.dropped = late;
        s.latency_ms = latency_ms;
        s.message = message;
        status_.Publish(s);
    }

    std::atomic<std::uint64_t> published{0}, late{0};
    std::atomic<double> latency_ms{0};

private:
    // On the heartbeat's thread: the master's calibration (kept for late joiners).
    void CheckCalibration() {
        for (const auto& m : master_calibration_.Take(4)) {
            std::vector<std::string> differ;
            for (const CameraInfo& mine : cameras_) {
                const CameraInfo* theirs = m.network.Find(mine.id);
                if (!theirs || net::CalibrationFingerprint({*theirs}) != net::CalibrationFingerprint({mine})) differ.push_back(mine.id);
            }
            const std::string problem = differ.empty() ? "" : fmt::format("calibration of {} differs from the master's", fmt::join(differ, ", "));
            if (problem == problem_) continue;
            if (!problem.empty())
                log::Warn("node {}: the master holds another calibration of camera(s) {} than this node: its outputs "
                          "are refused until they agree (docs/network.md)", name_, fmt::join(differ, ", "));
            else if (!problem_.empty())
                log::Info("node {}: the master's calibration now agrees with this node's", name_);
            problem_ = problem;
        }
    }

    net::Publisher<net::NodeStatus> status_;
    net::Subscriber<net::NetworkCalibrationMessage> master_calibration_;
    const std::string name_;
    const std::vector<std::string> ids_;
    const std::vector<CameraInfo> cameras_;
    const std::string calibration_;
    const net::ClockFn clock_;
    const Stamp started_ns_;
    std::string problem_;  // the heartbeat thread's only
    std::atomic<bool> running_{true};
    std::thread thread_;
};

int RunNode(const NodeFlags& o) {
    const int sources = !o.recording.empty() + !o.scenario.empty() + !o.live.empty();
    if (sources != 1) PERCEPT_THROW("percept node needs one of --recording, --scenario or --live");
    // The node's clock: the system clock, plus --clock-offset and --clock-drift when a test
    // wants a node whose clock is wrong. Its stamps and its clock replies use the same clock.
    const Stamp system_start = net::SystemNowNs();
    const auto clock_error = [&](Stamp system_ns) {
        return static_cast<Stamp>(o.clock_offset_ms * 1e6 + o.clock_drift_ppm * 1e-6 * static_cast<double>(system_ns - system_start));
    };
    const net::ClockFn node_clock = [&] {
        const Stamp now = net::SystemNowNs();
        return now + clock_error(now);
    };
    NodeFrames frames;
    frames.ids = SplitIds(o.cameras);
    if (!o.live.empty()) OpenLive(o, node_clock, frames);
    else if (!o.recording.empty()) OpenRecording(o, frames);
    else OpenScenario(o, frames);
    const std::vector<std::string>& ids = frames.ids;
    const NetworkInfo& source_network = frames.source->network();
    const std::string name = o.name.empty() ? fmt::format("node-{}", ids.front()) : o.name;
    const pipeline::PipelineConfig config = LoadConfig(o.config, o.estimator);
    net::Bus bus({o.bus.domain, o.bus.partition});
    net::Publisher<NodeOutput> outputs(bus);
    net::ClockResponder clock(bus, name, node_clock);
    std::vector<CameraInfo> node_cameras;
    for (const auto& id : ids) node_cameras.push_back(*source_network.Find(id));
    NodeHeartbeat heartbeat(bus, name, ids, node_cameras, node_clock);
    std::signal(SIGINT, OnStop);
    std::signal(SIGTERM, OnStop);

    // The master first (per-frame outputs are best effort and not kept for late joiners).
    const auto wait_until = Clock::now() + std::chrono::duration<double>(o.wait_s);
    while (outputs.Matched() == 0 && Clock::now() < wait_until && !g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (outputs.Matched() == 0) {
        std::cerr << fmt::format("node {}: no master in domain {} partition '{}' after {} s; publishing anyway\n", name,
                                 o.bus.domain, o.bus.partition, o.wait_s);
    }
    heartbeat.Start();

    // At the recorded speed: each output waits for its stamp's time since `first`, counted from
    // --start-at (so that several nodes of one recording or scenario keep its cameras
    // together). A node started after that (e.g. restarted) joins the recording where it is:
    // the frames due before it started are skipped unread, as a live camera's would be.
    Clock::time_point start = Clock::now();
    std::size_t skipped = 0;
    if (o.start_at > 0) {
        const double ahead_s = o.start_at - static_cast<double>(net::SystemNowNs()) * 1e-9;
        start += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(ahead_s));
        if (ahead_s < 0 && !o.as_fast && frames.reader)
            skipped = frames.reader->SkipUntil(frames.first + static_cast<Stamp>(-ahead_s * 1e9));
    }
    // "Behind" is two frame periods of the fastest of this node's cameras.
    double rate_hz = 1.0;
    for (const auto& id : ids) rate_hz = std::max(rate_hz, source_network.Find(id)->rate_hz);
    const double period_s = 1.0 / rate_hz;
    auto sink = [&](NodeOutput out) {
        if (g_stop) return;
        if (frames.live) {  // stamped on this node's clock already; published as soon as processed
            outputs.Publish(out);
            ++heartbeat.published;
            heartbeat.late = frames.live->dropped();
            return;
        }
        const auto due = start + std::chrono::nanoseconds(out.stamp_ns - frames.first);
        const auto now = Clock::now();
        if (!o.as_fast) {
            if (now < due) std::this_thread::sleep_until(due);
            else if (now - due > std::chrono::duration<double>(2 * period_s)) ++heartbeat.late;  // behind the recording
        }
        // A recording's stamps are taken as this node's clock (on one machine, the master's): a
        // wrong clock moves them as it would move a live camera's.
        out.stamp_ns += clock_error(net::SystemNowNs());
        const auto t0 = Clock::now();
        outputs.Publish(out);
        heartbeat.latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        ++heartbeat.published;
    };
    const pipeline::RunStats stats = pipeline::RunNodes(*frames.source, config, sink);
    heartbeat.Stop();
    heartbeat.Send(g_stop ? "stopped" : "done");
    if (!o.quiet) {
        std::cerr << fmt::format("node {}: {} outputs of {} published ({} frames failed, {} behind the recording{})\n", name,
                                 heartbeat.published.load(), fmt::join(ids, ", "), stats.failed_frames, heartbeat.late.load(),
                                 skipped ? fmt::format(", {} due before the node started skipped", skipped) : "");
    }
    // Let the last samples and the final heartbeat leave before the participant goes.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    return kOk;
}

struct MasterFlags {
    BusFlags bus;
    std::string network, config, estimator, out = "out/master";
    double duration_s = 0, track_rate_hz = 30, idle_s = 0, stale_s = 2.0;
    std::string clock_sync = "on";
    std::vector<std::string> udp;
    bool ros2 = false;
    net::FaultOptions faults;
    bool quiet = false;
    ViewFlags view;
};

using Json = nlohmann::json;

Json ClockJson(const net::ClockEstimate& c, Stamp now_ns) {
    if (!c.valid) return nullptr;
    return {{"offset_ms", c.OffsetAt(now_ns) * 1e-6}, {"offset_sigma_ms", c.offset_sigma_ms}, {"bound_ms", c.bound_ms},
            {"drift_ppm", c.drift_estimated ? Json(c.drift_ppm) : Json(nullptr)},
            {"drift_sigma_ppm", c.drift_estimated ? Json(c.drift_sigma_ppm) : Json(nullptr)},
            {"round_trip_ms", c.round_trip_ms}, {"exchanges", c.samples}};
}

// What the master knows of a node: its last heartbeat, when it came (this clock), whether it is
// stale (no heartbeat for --stale seconds without a final "done"), and whether its calibration
// is the master's.
struct NodeState {
    net::NodeStatus status;
    Clock::time_point heard;
    bool stale = false, calibration_ok = false;
    int stale_events = 0, restarts = 0;
    std::size_t refused = 0;
    double rate_hz = 0;  // outputs per second, from the frame counts of its heartbeats
};

// `percept master`: the bus on one side (node outputs and heartbeats in; tracks, calibration and
// clock replies out), pipeline::Master on the other, and between them each node's calibration
// check, clock correction and liveness.
class MasterProcess {
public:
    MasterProcess(const MasterFlags& o, const NetworkInfo& network, const pipeline::PipelineConfig& config,
                  const std::vector<net::UdpTarget>& udp_targets)
        : o_(o),
          network_(network),
          tracks_file_(fs::path(o.out) / "tracks.jsonl"),
          bus_({o.bus.domain, o.bus.partition, o.ros2}),
          outputs_(bus_),
          statuses_(bus_),
          tracks_out_(bus_),
          calibration_out_(bus_),
          sync_(o.clock_sync == "on"),
          faults_(o.faults),
          write_period_(o.track_rate_hz > 0 ? static_cast<Stamp>(1e9 / o.track_rate_hz) : 0),
          master_(network, config, [this](const NodeOutput& out, const track::SkeletonTracker&) { OnProcessed(out); }) {
        track_options_.joints = config.joint_output;
        // The cameras beside the tracks (percept view --tracks draws them).
        std::error_code ec;
        if (!fs::equivalent(o.network, fs::path(o.out) / "network.yaml", ec))
            io::WriteNetworkYaml(fs::path(o.out) / "network.yaml", network);
        if (o.view.on)
            live_ = std::make_unique<LiveView>(o.view, network, fmt::format("master, partition '{}'", o.bus.partition), o.quiet);
        calibration_out_.Publish({network, net::SystemNowNs(), net::CalibrationFingerprint(network.cameras)});
        if (sync_) clocks_.emplace(bus_);
        if (!udp_targets.empty()) udp_.emplace(udp_targets);
        for (const auto& c : network.cameras) expected_.insert(c.id);
    }

    void Run() {
        const Clock::time_point start = Clock::now();
        last_data_ = start;
        if (!o_.quiet)
            std::cerr << fmt::format("master: waiting for {} camera(s) in domain {} partition '{}'\n", expected_.size(),
                                     o_.bus.domain, o_.bus.partition);
        while (!g_stop) {
            outputs_.Wait(std::chrono::milliseconds(faults_.held() > 0 || !waiting_.empty() ? 5 : live_ ? 20 : 100));
            const std::size_t before = received_;
            TakeOutputs(256);
            if (received_ != before) last_data_ = Clock::now();
            for (const auto& s : statuses_.Take()) Heard(s);
            Drain(false);
            MarkStale();
            // The viewer sees stale nodes even when no output comes.
            if (live_ && (ViewDirty() || Clock::now() - last_view_ > std::chrono::milliseconds(500))) Show();
            const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
            if (o_.duration_s > 0 && elapsed >= o_.duration_s) break;
            if (o_.idle_s > 0 && received_ > 0 &&
                std::chrono::duration<double>(Clock::now() - last_data_).count() >= o_.idle_s)
                break;
            if (AllDone()) {
                // Every camera's node has finished: take what is still in flight, then stop.
                std::this_thread::sleep_for(std::chrono::milliseconds(200));
                TakeOutputs(100000);
                break;
            }
        }
        Drain(true);
        master_.Finish();
        tracks_file_.Close();
        std::ofstream(fs::path(o_.out) / "metrics.json") << Metrics().dump(2) << '\n';
        if (!o_.quiet) PrintSummary();
        if (live_) {
            Show();
            live_->Hold(g_stop);
        }
    }

private:
    // Where an output goes: pushed (stamp on the master's clock), refused, or kept waiting for
    // its node's heartbeat and first clock exchange (at most 2 s).
    enum class Route { kPush, kRefuse, kWait };

    // On the Master's thread, after each output: tracks.jsonl, the Tracks topic, UDP, the view.
    void OnProcessed(const NodeOutput& out) {
        if (lines_ != 0 && out.stamp_ns - last_written_ < write_period_) return;
        last_written_ = out.stamp_ns;
        net::TracksMessage msg{out.stamp_ns, master_.Tracks(track_options_)};
        const auto people = master_.PeopleTracks(out.stamp_ns);
        tracks_file_.Write(out.stamp_ns, out.camera_id, msg.tracks, people);
        tracks_out_.Publish(msg);
        if (udp_) udp_->Send(msg, people);
        ++lines_;
        if (live_) {
            std::lock_guard lock(view_mutex_);
            last_tracks_ = msg.tracks;
            last_people_ = people;
            last_stamp_ = out.stamp_ns;
            view_dirty_ = true;
        }
    }

    bool ViewDirty() {
        std::lock_guard lock(view_mutex_);
        return view_dirty_;
    }

    // The newest tracks (from the Master's thread) with the node table.
    void Show() {
        std::vector<Track> tracks, people;
        Stamp stamp;
        {
            std::lock_guard lock(view_mutex_);
            tracks = last_tracks_;
            people = last_people_;
            stamp = last_stamp_;  // 0 before the first output
            view_dirty_ = false;
        }
        live_->Publish(stamp, tracks, people, NodeRows());
        last_view_ = Clock::now();
    }

    std::vector<view::NodeRow> NodeRows() const {
        std::vector<view::NodeRow> rows;
        const Stamp now_ns = net::SystemNowNs();
        for (const auto& [name, n] : nodes_) {
            view::NodeRow r;
            r.name = name;
            r.cameras = n.status.cameras;
            r.rate_hz = n.rate_hz;
            r.frames = n.status.frames;
            r.dropped = n.status.dropped;
            r.latency_ms = n.status.latency_ms;
            if (clocks_) {
                const auto c = clocks_->Estimate(name);
                r.clock_valid = c.valid;
                if (c.valid) r.clock_offset_ms = c.OffsetAt(now_ns) * 1e-6, r.clock_sigma_ms = c.offset_sigma_ms;
            }
            r.stale = n.stale;
            r.message = !n.calibration_ok ? "calibration differs: refused" : n.status.message;
            rows.push_back(std::move(r));
        }
        return rows;
    }

    void WarnOnce(const std::string& key, const std::string& text) {
        if (warned_.insert(key).second) log::Warn("master: {}", text);
    }

    Route RouteOf(NodeOutput& out, bool waited_enough) {
        const auto n = node_of_camera_.find(out.camera_id);
        if (n == node_of_camera_.end()) {
            if (!waited_enough) return Route::kWait;
            WarnOnce("nohb-" + out.camera_id, fmt::format("no heartbeat names camera {}: its calibration is not checked "
                                                          "and its clock not corrected", out.camera_id));
            ++unsynced_;
            return Route::kPush;
        }
        NodeState& node = nodes_[n->second];
        if (!node.calibration_ok) {
            ++node.refused;
            ++refused_calibration_;
            return Route::kRefuse;
        }
        if (!sync_) return Route::kPush;
        const net::ClockEstimate c = clocks_->Estimate(n->second);
        if (!c.valid) {
            if (!waited_enough) return Route::kWait;
            WarnOnce("noclock-" + n->second,
                     fmt::format("node {} answers no clock request: its stamps are used as they are", n->second));
            ++unsynced_;
            return Route::kPush;
        }
        out.stamp_ns = c.Correct(out.stamp_ns, net::SystemNowNs());
        return Route::kPush;
    }

    void Deliver(NodeOutput out, bool waited_enough, Clock::time_point arrived) {
        switch (RouteOf(out, waited_enough)) {
            case Route::kPush: master_.Push(std::move(out)); break;
            case Route::kRefuse: break;
            case Route::kWait: waiting_.emplace_back(arrived, std::move(out)); break;
        }
    }

    void TakeOutputs(std::size_t max) {
        for (NodeOutput& out : outputs_.Take(max)) {
            if (!expected_.count(out.camera_id)) {
                if (unknown_++ == 0)
                    log::Warn("master: outputs of camera '{}', which {} does not hold, are ignored", out.camera_id, o_.network);
                continue;
            }
            ++received_;
            faults_.Push(std::move(out));
        }
    }

    // Those waiting first (oldest first), then what the network (and the injected faults) let through.
    void Drain(bool final) {
        std::deque<std::pair<Clock::time_point, NodeOutput>> again;
        again.swap(waiting_);
        for (auto& [arrived, out] : again)
            Deliver(std::move(out), final || Clock::now() - arrived > std::chrono::seconds(2), arrived);
        for (NodeOutput& out : final ? faults_.Flush() : faults_.Pop()) Deliver(std::move(out), final, Clock::now());
    }

    // A heartbeat: restarts, returns from stale, the node's calibration, its rate, "done".
    void Heard(const net::NodeStatus& s) {
        const bool first = !nodes_.count(s.node);
        NodeState& n = nodes_[s.node];
        if (!first && s.started_ns != n.status.started_ns) {
            ++n.restarts;
            log::Warn("master: node {} restarted (cameras {})", s.node, fmt::join(s.cameras, ", "));
            if (clocks_) clocks_->Reset(s.node);
        }
        if (n.stale) {
            log::Warn("master: node {} is back after {:.1f} s", s.node, std::chrono::duration<double>(Clock::now() - n.heard).count());
            n.stale = false;
        }
        if (first || s.calibration != n.status.calibration || s.cameras != n.status.cameras) CheckCalibration(s, n);
        const double dt = std::chrono::duration<double>(Clock::now() - n.heard).count();
        if (!first && dt > 0.2 && s.frames >= n.status.frames && s.started_ns == n.status.started_ns)
            n.rate_hz = static_cast<double>(s.frames - n.status.frames) / dt;
        n.status = s;
        n.heard = Clock::now();
        if (first && clocks_) clocks_->Poke();  // its outputs wait for a first exchange
        if (first && !o_.quiet) std::cerr << fmt::format("master: node {} ({})\n", s.node, fmt::join(s.cameras, ", "));
        if (s.message == "done" || s.message == "stopped")
            for (const auto& c : s.cameras) done_.insert(c);
    }

    void CheckCalibration(const net::NodeStatus& s, NodeState& n) {
        std::vector<CameraInfo> mine;
        for (const auto& id : s.cameras)
            if (const CameraInfo* c = network_.Find(id)) mine.push_back(*c);
        n.calibration_ok = mine.size() == s.cameras.size() && net::CalibrationFingerprint(mine) == s.calibration;
        if (!n.calibration_ok) {
            WarnOnce("calib-" + s.node + s.calibration,
                     fmt::format("node {} holds another calibration of cameras {} than {} (fingerprint {}, here {}): "
                                 "its outputs are refused until they agree",
                                 s.node, fmt::join(s.cameras, ", "), o_.network, s.calibration.empty() ? "none" : s.calibration,
                                 net::CalibrationFingerprint(mine)));
        }
        for (const auto& c : s.cameras) node_of_camera_[c] = s.node;
    }

    void MarkStale() {
        for (auto& [name, n] : nodes_) {
            const double silent = std::chrono::duration<double>(Clock::now() - n.heard).count();
            if (!n.stale && silent >= o_.stale_s && n.status.message != "done" && n.status.message != "stopped") {
                n.stale = true;
                ++n.stale_events;
                log::Warn("master: node {} is stale: no heartbeat for {:.1f} s (cameras {})", name, silent,
                          fmt::join(n.status.cameras, ", "));
            }
        }
    }

    bool AllDone() const {
        return !expected_.empty() && done_.size() >= expected_.size() &&
               std::all_of(expected_.begin(), expected_.end(), [&](const std::string& id) { return done_.count(id) > 0; });
    }

    Json Metrics() const {
        const auto& ms = master_.stats();
        const Stamp now_ns = net::SystemNowNs();
        const auto& fs_ = faults_.stats();
        Json m = {{"received", received_}, {"rejected", outputs_.rejected()}, {"unknown_camera", unknown_},
                  {"refused_calibration", refused_calibration_}, {"clock_sync", sync_}, {"unsynced", unsynced_},
                  {"track_lines", lines_}, {"nodes", nodes_.size()},
                  {"master", {{"processed", ms.processed}, {"late", ms.late}, {"duplicates", ms.duplicates},
                              {"camera_stops", ms.camera_stops}}}};
        if (o_.faults.any()) {
            m["injected"] = {{"in", fs_.in}, {"lost", fs_.lost}, {"duplicated", fs_.duplicated}, {"reordered", fs_.reordered},
                             {"delay_ms", o_.faults.delay_ms}};
        }
        if (udp_) m["udp"] = {{"packets", udp_->packets()}, {"errors", udp_->errors()}, {"largest_bytes", udp_->largest()}};
        for (const auto& [name, n] : nodes_) {
            m["node_status"][name] = {{"cameras", n.status.cameras}, {"frames", n.status.frames}, {"dropped", n.status.dropped},
                                      {"last_message", n.status.message}, {"stale_events", n.stale_events},
                                      {"stale_at_end", n.stale}, {"restarts", n.restarts},
                                      {"calibration", n.calibration_ok ? "ok" : "mismatch"}, {"refused", n.refused},
                                      {"clock", clocks_ ? ClockJson(clocks_->Estimate(name), now_ns) : Json(nullptr)}};
        }
        return m;
    }

    void PrintSummary() const {
        std::cerr << fmt::format("master: {} outputs from {} node(s), {} rejected, {} refused; wrote {}\n", received_,
                                 nodes_.size(), outputs_.rejected(), refused_calibration_,
                                 (fs::path(o_.out) / "tracks.jsonl").string());
        if (!clocks_) return;
        const Stamp now_ns = net::SystemNowNs();
        for (const auto& [name, n] : nodes_) {
            const auto c = clocks_->Estimate(name);
            if (!c.valid) continue;
            std::cerr << fmt::format("master: node {} clock {:+.3f} ms ± {:.3f} (bound {:.3f}), drift {}\n", name,
                                     c.OffsetAt(now_ns) * 1e-6, c.offset_sigma_ms, c.bound_ms,
                                     c.drift_estimated ? fmt::format("{:+.1f} ± {:.1f} ppm", c.drift_ppm, c.drift_sigma_ppm)
                                                       : std::string("not yet estimated"));
        }
    }

    const MasterFlags& o_;
    const NetworkInfo& network_;
    io::TrackStreamWriter tracks_file_;
    std::unique_ptr<LiveView> live_;
    // The newest tracks, from the Master's thread, for the view.
    std::mutex view_mutex_;
    std::vector<Track> last_tracks_, last_people_;
    Stamp last_stamp_ = 0;
    bool view_dirty_ = false;
    Clock::time_point last_view_ = Clock::now();

    net::Bus bus_;
    net::Subscriber<NodeOutput> outputs_;
    net::Subscriber<net::NodeStatus> statuses_;
    net::Publisher<net::TracksMessage> tracks_out_;
    net::Publisher<net::NetworkCalibrationMessage> calibration_out_;
    const bool sync_;
    std::optional<net::ClockMaster> clocks_;
    std::optional<net::UdpStream> udp_;
    net::FaultInjector<NodeOutput> faults_;

    track::TrackOutputOptions track_options_;
    const Stamp write_period_;
    Stamp last_written_ = 0;
    std::size_t lines_ = 0, received_ = 0, unknown_ = 0, refused_calibration_ = 0, unsynced_ = 0;
    Clock::time_point last_data_;

    std::set<std::string> expected_, done_;
    std::map<std::string, NodeState> nodes_;
    std::map<std::string, std::string> node_of_camera_;
    std::deque<std::pair<Clock::time_point, NodeOutput>> waiting_;
    std::set<std::string> warned_;

    pipeline::Master master_;  // last: its thread calls OnProcessed, which uses the members above
};

int RunMaster(const MasterFlags& o) {
    const NetworkInfo network = io::ReadNetworkYaml(o.network);
    const pipeline::PipelineConfig config = LoadConfig(o.config, o.estimator);
    o.faults.Validate();
    std::vector<net::UdpTarget> udp_targets;
    for (const auto& t : o.udp) udp_targets.push_back(net::ParseUdpTarget(t));
    fs::create_directories(o.out);
    std::signal(SIGINT, OnStop);
    std::signal(SIGTERM, OnStop);
    MasterProcess process(o, network, config, udp_targets);
    process.Run();
    return kOk;
}

}  // namespace

int RunNetworkDemo(const NetworkDemo& d) {
    sim::Scenario scenario = sim::LoadScenario(FindScenario(d.scenario));
    if (d.duration_s > 0) scenario.duration_s = std::min(scenario.duration_s, d.duration_s);
    const std::string name = scenario.name;
    std::vector<std::string> cameras;
    for (const auto& c : scenario.cameras) cameras.push_back(c.id);
    fs::create_directories(d.out);
    {
        sim::SimOptions so;
        so.labels = false;
        const sim::Simulator simulator(std::move(scenario), so);
        io::WriteNetworkYaml(fs::path(d.out) / "network.yaml", simulator.network());
    }
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) PERCEPT_THROW("demo --network: cannot find the percept executable: {}", ec.message());
    // A partition of its own: two demos on one machine (or a LAN) do not mix.
    std::random_device rd;
    const std::string partition = fmt::format("demo-{}-{:08x}", ::getpid(), rd());
    // The nodes start the scenario together, once every process is up (models loaded).
    const double lead_s = 3.0 + (d.estimator == "oracle" ? 0.0 : 0.5 * static_cast<double>(cameras.size()));
    const std::string start_at = fmt::format("{:.3f}", static_cast<double>(net::SystemNowNs()) * 1e-9 + lead_s);
    auto common = [&](std::vector<std::string> args) {
        args.insert(args.end(), {"--domain", std::to_string(d.domain), "--partition", partition});
        if (!d.config.empty()) args.insert(args.end(), {"--config", d.config});
        if (!d.estimator.empty()) args.insert(args.end(), {"--estimator", d.estimator});
        return args;
    };
    auto spawn = [&](const std::vector<std::string>& args, const fs::path& log) {
        std::vector<char*> argv;
        std::vector<std::string> all = {exe.string()};
        all.insert(all.end(), args.begin(), args.end());
        for (auto& a : all) argv.push_back(a.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t files;
        posix_spawn_file_actions_init(&files);
        if (!log.empty()) {
            posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
            posix_spawn_file_actions_adddup2(&files, 1, 2);
        }
        pid_t pid = 0;
        const int rc = posix_spawn(&pid, exe.c_str(), &files, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&files);
        if (rc != 0) PERCEPT_THROW("demo --network: cannot start {}: {}", all[1], std::strerror(rc));
        return pid;
    };
    if (!d.quiet) {
        std::cerr << fmt::format("demo --network: '{}', a master and {} node processes over DDS (domain {}, partition {}), "
                                 "into {}; node logs in {}/node-*.log\n",
                                 name, cameras.size(), d.domain, partition, d.out, d.out);
    }
    const fs::path master_log = fs::path(d.out) / "master.log";
    std::vector<std::string> master_args = {"master", "--network", (fs::path(d.out) / "network.yaml").string(), "--out", d.out, "--quiet"};
    for (const auto& a : ViewArgs(d.view)) master_args.push_back(a);
    std::signal(SIGINT, OnStop);
    std::signal(SIGTERM, OnStop);
    const pid_t master = spawn(common(master_args), d.quiet ? master_log : fs::path());
    std::vector<std::pair<std::string, pid_t>> nodes;
    for (const auto& id : cameras) {
        std::vector<std::string> args = {"node", "--scenario", d.scenario, "--cameras", id, "--start-at", start_at, "--quiet"};
        if (d.duration_s > 0) args.insert(args.end(), {"--duration", fmt::format("{}", d.duration_s)});
        nodes.emplace_back(id, spawn(common(args), fs::path(d.out) / fmt::format("node-{}.log", id)));
    }
    {
        // Who is who, for tools and tests that stop one of them.
        Json pids = {{"master", master}, {"nodes", Json::object()}};
        for (const auto& [id, pid] : nodes) pids["nodes"][id] = pid;
        std::ofstream(fs::path(d.out) / "pids.json") << pids.dump() << '\n';
    }
    int failures = 0;
    bool forwarded = false;
    auto wait = [&](pid_t pid, const std::string& what) {
        int status = 0;
        // Ctrl-C (or SIGTERM) stops the children too, which then write their outputs.
        for (;;) {
            const pid_t r = ::waitpid(pid, &status, WNOHANG);
            if (r == pid || (r < 0 && errno != EINTR)) break;
            if (g_stop && !forwarded) {
                forwarded = true;
                ::kill(master, SIGTERM);
                for (const auto& [id, p] : nodes) ::kill(p, SIGTERM);
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        if (g_stop && WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) return;  // stopped as asked
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
            ++failures;
            log::Warn("demo --network: {} failed ({})", what,
                      WIFEXITED(status) ? fmt::format("exit {}", WEXITSTATUS(status)) : fmt::format("signal {}", WTERMSIG(status)));
        }
    };
    for (const auto& [id, pid] : nodes) wait(pid, "the node of " + id);
    wait(master, "the master");
    if (!d.quiet) std::cerr << fmt::format("demo --network: wrote {}\n", (fs::path(d.out) / "tracks.jsonl").string());
    return failures == 0 ? kOk : kFailure;
}

void AddNodeCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<NodeFlags>();
    CLI::App* cmd = app.add_subcommand("node", "Run camera nodes on a recording's, a simulated scenario's or a live sensor's cameras and publish their outputs "
                                               "over DDS to a percept master (docs/network.md).");
    cmd->add_option("--recording", o->recording, "recording folder");
    cmd->add_option("--live", o->live, "or a live sensor: openni2 (one camera, --cameras ID, with --network)")
        ->check(CLI::IsMember({"openni2"}));
    cmd->add_option("--uri", o->uri, "with --live: the device URI or an .oni file (default: the first device)");
    cmd->add_option("--network", o->network, "with --live: the calibrated network.yaml (the camera's intrinsics and pose)");
    cmd->add_option("--scenario", o->scenario, "or a simulated scenario (name or YAML file), rendered by the node");
    cmd->add_option("--duration", o->duration_s, "with --scenario: seconds of it (0: all)")->check(Seconds());
    cmd->add_option("--cameras", o->cameras, "comma-separated camera ids (default: all)");
    cmd->add_option("--config", o->config, "pipeline YAML (the same as the master's)");
    cmd->add_option("--estimator", o->estimator, "2D pose estimator: oracle, movenet or posenet")
        ->check(CLI::IsMember({"oracle", "movenet", "posenet"}));
    cmd->add_option("--name", o->name, "the node's name in heartbeats (default: node-<first camera>)");
    cmd->add_flag("--as-fast", o->as_fast, "as fast as it can (default: at the recorded speed)");
    cmd->add_option("--wait", o->wait_s, "seconds to wait for a master before publishing")->capture_default_str();
    cmd->add_option("--start-at", o->start_at, "play the recording from this time (seconds since 1970, e.g. "
                                               "$(($(date +%s) + 3))): nodes given the same time keep its cameras "
                                               "together (default: when the master is found)")
        ->check(Positive());
    cmd->add_flag("--quiet", o->quiet, "no summary on stderr");
    cmd->add_option("--clock-offset", o->clock_offset_ms, "for tests: run the node's clock this many ms ahead of the system's")
        ->check(CLI::Range(-1e6, 1e6))->group("Fault injection");
    cmd->add_option("--clock-drift", o->clock_drift_ppm, "for tests: the node's clock gains this many ppm")
        ->check(CLI::Range(-1e4, 1e4))->group("Fault injection");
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
    cmd->add_option("--track-rate", o->track_rate_hz, "tracks.jsonl lines and Tracks messages per second at most (0: every instant)")
        ->capture_default_str()->check(NonNegative());
    cmd->add_option("--duration", o->duration_s, "stop after this many seconds (0: when every camera's node is done)")
        ->capture_default_str()->check(Seconds());
    cmd->add_option("--idle", o->idle_s, "stop when no output came for this many seconds (0: never)")
        ->capture_default_str()->check(Seconds());
    cmd->add_option("--stale", o->stale_s, "a node without a heartbeat for this many seconds is reported stale")
        ->capture_default_str()->check(Positive());
    cmd->add_option("--clock-sync", o->clock_sync, "estimate each node's clock offset and drift and put its stamps on "
                                                   "the master's clock (off: when a recording is replayed on several "
                                                   "machines, its stamps are already common)")
        ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
    cmd->add_option("--udp", o->udp, "also stream the tracks as JSON over UDP to HOST:PORT (repeatable; "
                                     "OpenPTrack's layout, docs/network.md)");
    cmd->add_flag("--ros2", o->ros2, "publish the tracks where ROS 2 nodes of the same domain read them: "
                                     "/percept/tracks, percept_msgs/msg/Tracks (ros/percept_msgs), outside the partition");
    cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
    AddViewFlags(cmd, o->view);
    cmd->add_option("--inject-loss", o->faults.loss, "for tests: lose this share of node outputs")->group("Fault injection");
    cmd->add_option("--inject-duplicate", o->faults.duplicate, "for tests: repeat this share of node outputs")->group("Fault injection");
    cmd->add_option("--inject-reorder", o->faults.reorder, "for tests: hold this share of node outputs up to 70 ms more, "
                                                           "so they come after newer ones")->group("Fault injection");
    cmd->add_option("--inject-delay", o->faults.delay_ms, "for tests: hold every node output this many ms")->group("Fault injection");
    cmd->add_option("--inject-seed", o->faults.seed, "seed of the injected faults")->group("Fault injection");
    AddBusFlags(cmd, o->bus);
    cmd->callback([&run, o] { run = [o] { return RunMaster(*o); }; });
}

}  // namespace percept::apps
