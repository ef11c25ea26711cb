#include "NetLoad.hpp"

#include "percept/core/Error.hpp"
#include "percept/net/Bus.hpp"
#include "percept/net/ClockService.hpp"
#include "percept/pipeline/Master.hpp"
#include "percept/sim/Simulator.hpp"
#include "percept/view/ViewServer.hpp"
#include "percept/view/ViewState.hpp"

#include "WsClient.hpp"

#include <fmt/format.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <fstream>
#include <mutex>
#include <random>
#include <thread>

namespace percept::bench {
namespace {

using Clock = std::chrono::steady_clock;

sim::Scenario LoadScenario(const LoadOptions& o) {
    sim::Scenario s = sim::LoadScenario(o.scenario_dir + "/" + o.scenario + ".yaml");
    if (o.nodes < 1 || o.nodes > static_cast<int>(s.cameras.size()))
        PERCEPT_THROW("load: scenario {} has {} cameras, not {}", o.scenario, s.cameras.size(), o.nodes);
    s.cameras.resize(static_cast<std::size_t>(o.nodes));
    return s;
}

// One camera's output at time t: the people it sees, as a depth camera's node would send them
// (camera frame, 1 cm + 0.5 % of depth noise, that as covariance), and their detections.
class OutputMaker {
public:
    OutputMaker(const sim::Simulator& sim, std::size_t camera, std::uint32_t seed)
        : sim_(sim), camera_(sim.network().cameras[camera]), rng_(seed) {}

    NodeOutput At(double t_s, Stamp stamp, std::int64_t index) {
        NodeOutput out;
        out.camera_id = camera_.id;
        out.stamp_ns = stamp;
        out.frame_index = index;
        out.T_world_cam = camera_.T_world_cam;
        const Isometry3d T_cam_world = camera_.T_world_cam.inverse();
        const Intrinsics& k = *camera_.depth;
        for (const PersonTruth& p : sim_.TruthAt(std::fmod(t_s, std::max(1.0, sim_.scenario().duration_s))).people) {
            const auto center = p.skeleton.MeanPosition();
            if (!center) continue;
            const Eigen::Vector3d c = T_cam_world * *center;
            if (c.z() < 0.5 || c.z() > 8.0 || !k.Contains(k.Project(c))) continue;
            Skeleton3D s;
            double top_z = -1e9;
            Eigen::Vector3d top = c;
            for (int j = 0; j < kNumJoints; ++j) {
                const Joint3D& in = p.skeleton.joints[static_cast<std::size_t>(j)];
                if (!in.valid) continue;
                Joint3D& o = s.joints[static_cast<std::size_t>(j)];
                const Eigen::Vector3d q = T_cam_world * in.position;
                const double sigma = 0.01 + 0.005 * q.z();
                std::normal_distribution<double> noise(0.0, sigma);
                o.position = q + Eigen::Vector3d(noise(rng_), noise(rng_), noise(rng_));
                o.covariance = Eigen::Matrix3d::Identity() * sigma * sigma;
                o.confidence = 0.9f;
                o.valid = true;
                if (in.position.z() > top_z) top_z = in.position.z(), top = q;
            }
            s.score = 0.9f;
            out.skeletons.push_back(s);
            out.detections.push_back({c, top, top_z, 0.9f});
        }
        return out;
    }

private:
    const sim::Simulator& sim_;
    const CameraInfo& camera_;
    std::mt19937 rng_;
};

// The schedule of camera `i`: R Hz from `t0`, each camera a fraction of a period later.
struct Schedule {
    Clock::time_point t0;
    double period_s;
    int camera, cameras;
    Clock::time_point Due(std::int64_t k) const {
        const double s = (static_cast<double>(k) + static_cast<double>(camera) / cameras) * period_s;
        return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
    }
};

double RssMb() {
    std::ifstream in("/proc/self/statm");
    long pages_total = 0, pages_resident = 0;
    in >> pages_total >> pages_resident;
    return static_cast<double>(pages_resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double ThreadCpuS() {
    timespec ts{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double ProcessCpuS() {
    rusage u{};
    ::getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// CDR payload sizes (XCDR1, @final): enough to state a message's size.
std::size_t SkeletonBytes() { return 4 + static_cast<std::size_t>(kNumJoints) * 80 + 4 + 4 + 8; }
std::size_t NodeOutputBytes(const NodeOutput& o) {
    return 4 + o.camera_id.size() + 1 + 3 + 16 + 56 + 4 + o.detections.size() * 64 + 4 + o.skeletons.size() * SkeletonBytes() + 4 + 4;
}
std::size_t TracksBytes(const std::vector<Track>& tracks) {
    return 8 + 4 + tracks.size() * (16 + 4 + 16 + 48 + 1 + 7 + SkeletonBytes() + 8 + 1 + 7 + 16 + 8);
}

std::size_t Expected(const LoadOptions& o) {
    return static_cast<std::size_t>(static_cast<double>(o.nodes) * o.rate_hz * (o.seconds + 1));
}

// The master's side, shared by both modes: Push, latency per processed output, Tracks at 30 Hz.
class MasterSide {
public:
    MasterSide(const NetworkInfo& network, std::size_t expected_outputs, std::function<void(const net::TracksMessage&)> publish)
        : publish_(std::move(publish)),
          master_(network, pipeline::PipelineConfig{}, [this](const NodeOutput& out, const track::SkeletonTracker&) {
              // Not the outputs the end of the run flushes (nothing newer came to release them).
              if (!finishing_) latencies_ms_.push_back(static_cast<double>(net::SystemNowNs() - out.stamp_ns) * 1e-6);
              if (out.stamp_ns - last_tracks_ >= 33'333'333) {
                  last_tracks_ = out.stamp_ns;
                  net::TracksMessage m{out.stamp_ns, master_.Tracks()};
                  max_tracks_ = std::max(max_tracks_, static_cast<double>(m.tracks.size()));
                  if (tracks_bytes_ == 0 && m.tracks.size() == 8) tracks_bytes_ = TracksBytes(m.tracks);
                  publish_(m);
                  ++tracks_published_;
              }
          }) {
        latencies_ms_.reserve(expected_outputs + 1024);  // so that the bench's own record is not "growth"
    }
    void Push(NodeOutput out) {
        ++received_;
        people_ += out.skeletons.size();
        if (node_output_bytes_ == 0 && out.skeletons.size() == 4) node_output_bytes_ = NodeOutputBytes(out);
        master_.Push(std::move(out));
    }
    /// Memory at `fraction` of the run: kept for the first and the last fifth.
    void Sample(double fraction) {
        if (fraction < 0.2) early_.push_back(RssMb());
        else if (fraction > 0.8) late_.push_back(RssMb());
    }
    LoadResult Finish(const std::string& mode) {
        finishing_ = true;
        master_.Finish();
        LoadResult r;
        r.mode = mode;
        r.received = received_;
        r.processed = master_.stats().processed;
        r.late = master_.stats().late;
        r.tracks_published = tracks_published_;
        std::sort(latencies_ms_.begin(), latencies_ms_.end());
        auto q = [&](double p) { return latencies_ms_.empty() ? 0.0 : latencies_ms_[static_cast<std::size_t>(p * static_cast<double>(latencies_ms_.size() - 1))]; };
        r.latency_p50_ms = q(0.5);
        r.latency_p99_ms = q(0.99);
        r.latency_max_ms = latencies_ms_.empty() ? 0 : latencies_ms_.back();
        auto mean = [](const std::vector<double>& v) {
            double s = 0;
            for (double x : v) s += x;
            return v.empty() ? 0.0 : s / static_cast<double>(v.size());
        };
        r.rss_early_mb = mean(early_);
        r.rss_late_mb = mean(late_);
        r.people_per_output = received_ ? static_cast<double>(people_) / static_cast<double>(received_) : 0;
        r.node_output_bytes = node_output_bytes_;
        r.tracks_bytes = tracks_bytes_;
        r.max_tracks = max_tracks_;
        return r;
    }

private:
    std::function<void(const net::TracksMessage&)> publish_;
    pipeline::Master master_;
    std::vector<double> latencies_ms_, early_, late_;
    Stamp last_tracks_ = 0;
    std::size_t received_ = 0, people_ = 0, tracks_published_ = 0, node_output_bytes_ = 0, tracks_bytes_ = 0;
    double max_tracks_ = 0;
    bool finishing_ = false;
};

// A node's loop: outputs on schedule until `seconds` have passed; returns how many it sent.
template <typename Send>
std::size_t NodeLoop(const sim::Simulator& sim, int camera, const LoadOptions& o, Clock::time_point t0, Send send) {
    OutputMaker maker(sim, static_cast<std::size_t>(camera), 1000u + static_cast<std::uint32_t>(camera));
    const Schedule schedule{t0, 1.0 / o.rate_hz, camera, o.nodes};
    std::size_t sent = 0;
    for (std::int64_t k = 0;; ++k) {
        const auto due = schedule.Due(k);
        if (due > t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds))) break;
        std::this_thread::sleep_until(due);
        const double t = std::chrono::duration<double>(due - t0).count();
        send(maker.At(t, net::SystemNowNs(), k));
        ++sent;
    }
    return sent;
}

LoadResult RunInProcess(const LoadOptions& o) {
    const sim::Simulator sim(LoadScenario(o));
    std::mutex mutex;
    std::condition_variable ready;
    std::deque<NodeOutput> queue;
    std::atomic<int> running{o.nodes};
    std::atomic<std::size_t> sent{0};
    net::TracksMessage last;
    // The viewer: its server in the master, N pages on this machine reading every state.
    std::unique_ptr<view::ViewServer> viewer;
    std::vector<std::unique_ptr<test::WsClient>> pages;
    std::vector<std::thread> readers;
    std::atomic<bool> reading{true};
    if (o.viewers >= 0) {
        view::ViewServerOptions vo;
        vo.listen = "127.0.0.1:0";
        vo.web_root = o.web_root;
        vo.max_clients = static_cast<std::size_t>(std::max(128, o.viewers + 8));
        viewer = std::make_unique<view::ViewServer>(vo);
        view::SceneInfo scene;
        scene.network = sim.network();
        viewer->SetScene(view::SceneJson(scene));
        for (int i = 0; i < o.viewers; ++i) {
            pages.push_back(std::make_unique<test::WsClient>());
            if (!pages.back()->Connect(viewer->port())) PERCEPT_THROW("load: viewer page {} could not connect", i);
        }
        for (auto& p : pages)
            readers.emplace_back([&reading, c = p.get()] {
                while (reading) c->Receive(100);
            });
    }
    MasterSide master(sim.network(), Expected(o), [&](const net::TracksMessage& m) {
        last = m;
        if (viewer) viewer->Publish(view::StateJson(m.stamp_ns, 0.0, m.tracks, {}, {}));
    });
    const Clock::time_point t0 = Clock::now() + std::chrono::milliseconds(200);
    std::vector<std::thread> nodes;
    for (int c = 0; c < o.nodes; ++c) {
        nodes.emplace_back([&, c] {
            sent += NodeLoop(sim, c, o, t0, [&](NodeOutput out) {
                std::lock_guard<std::mutex> lock(mutex);
                queue.push_back(std::move(out));
                ready.notify_one();
            });
            --running;
            ready.notify_one();
        });
    }
    const double cpu0 = ThreadCpuS();
    const Clock::time_point start = Clock::now();
    Clock::time_point next_sample = start;
    while (true) {
        std::deque<NodeOutput> batch;
        {
            std::unique_lock<std::mutex> lock(mutex);
            ready.wait_for(lock, std::chrono::milliseconds(50), [&] { return !queue.empty() || running == 0; });
            batch.swap(queue);
            if (batch.empty() && running == 0) break;
        }
        for (NodeOutput& out : batch) master.Push(std::move(out));
        if (Clock::now() >= next_sample) {
            master.Sample(std::chrono::duration<double>(Clock::now() - start).count() / o.seconds);
            next_sample += std::chrono::milliseconds(500);
        }
    }
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const double cpu = ThreadCpuS() - cpu0;
    for (auto& t : nodes) t.join();
    LoadResult r = master.Finish("in-process");
    r.sent = sent;
    r.master_cpu_percent = 100.0 * cpu / wall;
    if (viewer) {
        const auto vs = viewer->stats();
        r.viewer_pages = vs.clients;
        r.viewer_states = vs.states;
        r.viewer_sent = vs.sent;
        r.viewer_skipped = vs.skipped;
        r.viewer_dropped = vs.dropped_slow + vs.dropped_bad;
        reading = false;
        for (auto& t : readers) t.join();
    }
    return r;
}

LoadResult RunDds(const LoadOptions& o) {
    // The nodes: one process each, forked before this process starts DDS or any thread.
    const auto start_at = net::SystemNowNs() + 2'000'000'000;  // all start together, 2 s from now
    std::vector<pid_t> children;
    for (int c = 0; c < o.nodes; ++c) {
        const pid_t pid = ::fork();
        if (pid < 0) PERCEPT_THROW("load: fork failed");
        if (pid == 0) {
            int code = 0;
            try {
                const sim::Simulator sim(LoadScenario(o));
                net::Bus bus({o.domain, o.partition});
                net::Publisher<NodeOutput> outputs(bus);
                net::Publisher<net::NodeStatus> status(bus);
                const auto wait = std::chrono::nanoseconds(std::max<Stamp>(0, start_at - net::SystemNowNs()));
                const Clock::time_point t0 = Clock::now() + wait;
                const std::string id = sim.network().cameras[static_cast<std::size_t>(c)].id;
                const std::size_t sent = NodeLoop(sim, c, o, t0, [&](const NodeOutput& out) { outputs.Publish(out); });
                net::NodeStatus s;
                s.node = "load-" + id;
                s.cameras = {id};
                s.frames = sent;
                s.message = "done";
                status.Publish(s);
                std::this_thread::sleep_for(std::chrono::milliseconds(500));
            } catch (const std::exception& e) {
                std::fprintf(stderr, "load node %d: %s\n", c, e.what());
                code = 1;
            }
            std::fflush(stderr);
            ::_exit(code);
        }
        children.push_back(pid);
    }
    const sim::Simulator sim(LoadScenario(o));
    net::Bus bus({o.domain, o.partition});
    net::Subscriber<NodeOutput> outputs(bus);
    net::Subscriber<net::NodeStatus> statuses(bus);
    net::Publisher<net::TracksMessage> tracks(bus);
    MasterSide master(sim.network(), Expected(o), [&](const net::TracksMessage& m) { tracks.Publish(m); });
    std::size_t sent = 0;
    int done = 0;
    const double cpu0 = ProcessCpuS();
    const Clock::time_point start = Clock::now() + std::chrono::nanoseconds(start_at - net::SystemNowNs());
    Clock::time_point next_sample = start;
    const Clock::time_point give_up = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds + 20));
    while (done < o.nodes && Clock::now() < give_up) {
        outputs.Wait(std::chrono::milliseconds(50));
        for (NodeOutput& out : outputs.Take(1024)) master.Push(std::move(out));
        for (const auto& s : statuses.Take())
            if (s.message == "done") sent += s.frames, ++done;
        if (Clock::now() >= next_sample && Clock::now() >= start) {
            master.Sample(std::chrono::duration<double>(Clock::now() - start).count() / o.seconds);
            next_sample += std::chrono::milliseconds(500);
        }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    for (NodeOutput& out : outputs.Take(100000)) master.Push(std::move(out));
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const double cpu = ProcessCpuS() - cpu0;
    int failed = 0;
    for (const pid_t pid : children) {
        int status = 0;
        ::waitpid(pid, &status, 0);
        failed += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    if (failed) PERCEPT_THROW("load: {} node process(es) failed", failed);
    if (done < o.nodes) PERCEPT_THROW("load: only {} of {} nodes said they were done", done, o.nodes);
    LoadResult r = master.Finish("dds");
    r.sent = sent;
    r.master_cpu_percent = 100.0 * cpu / wall;
    return r;
}

}  // namespace

LoadResult RunLoad(const LoadOptions& options, const std::string& mode) {
    if (mode == "dds") return RunDds(options);
    if (mode == "in-process") return RunInProcess(options);
    PERCEPT_THROW("load: mode is dds or in-process, not '{}'", mode);
}

std::string LoadTable(const LoadOptions& o, const LoadResult& dds, const LoadResult& base) {
    std::string t = fmt::format("{} nodes x {:.0f} Hz, scenario {} ({:.1f} people per output, up to {:.0f} tracks), {:.0f} s\n\n",
                                o.nodes, o.rate_hz, o.scenario, dds.people_per_output, dds.max_tracks, o.seconds);
    t += "| | DDS (a process per node) | in-process queue (baseline) |\n|---|---|---|\n";
    auto row = [&](const char* name, const std::string& a, const std::string& b) { t += fmt::format("| {} | {} | {} |\n", name, a, b); };
    auto ms = [](double v) { return fmt::format("{:.1f} ms", v); };
    row("latency p50 (stamp to processed)", ms(dds.latency_p50_ms), ms(base.latency_p50_ms));
    row("latency p99", ms(dds.latency_p99_ms), ms(base.latency_p99_ms));
    row("latency max", ms(dds.latency_max_ms), ms(base.latency_max_ms));
    row("outputs sent / received / lost", fmt::format("{} / {} / {}", dds.sent, dds.received, dds.sent - std::min(dds.sent, dds.received)),
        fmt::format("{} / {} / {}", base.sent, base.received, base.sent - std::min(base.sent, base.received)));
    row("dropped as late by the master", fmt::format("{}", dds.late), fmt::format("{}", base.late));
    row("master CPU (of one core)", fmt::format("{:.0f} % (process)", dds.master_cpu_percent), fmt::format("{:.0f} % (thread)", base.master_cpu_percent));
    row("master memory, first / last fifth", fmt::format("{:.1f} / {:.1f} MB", dds.rss_early_mb, dds.rss_late_mb),
        fmt::format("{:.1f} / {:.1f} MB", base.rss_early_mb, base.rss_late_mb));
    row("Tracks published", fmt::format("{}", dds.tracks_published), fmt::format("{}", base.tracks_published));
    t += fmt::format("\nMessage sizes (CDR payload, computed from the types): a NodeOutput with 4 skeletons {} bytes (each "
                     "skeleton {} bytes); Tracks with 8 skeleton tracks {} bytes.\n",
                     dds.node_output_bytes, SkeletonBytes(), dds.tracks_bytes);
    return t;
}

}  // namespace percept::bench
