#include "View.hpp"

#include "Commands.hpp"
#include "Paths.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/OccupancyMapIo.hpp"
#include "percept/io/Recording.hpp"
#include "percept/io/TrackStream.hpp"
#include "percept/sim/Simulator.hpp"
#include "percept/view/ViewServer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <condition_variable>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

namespace percept::apps {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

void AddViewFlags(CLI::App* cmd, ViewFlags& f) {
    cmd->add_flag("--view", f.on, "serve the live viewer (a web page: 3D view, top view, nodes; docs/viewer.md)")->group("Viewer");
    cmd->add_option("--listen", f.listen, "with --view: HOST:PORT to serve it on (0.0.0.0:PORT opens it to the LAN)")
        ->capture_default_str()->group("Viewer");
    cmd->add_option("--view-hold", f.hold_s, "with --view: after the run, keep serving this many seconds (-1: until Ctrl-C)")
        ->capture_default_str()->group("Viewer");
    cmd->add_option("--map", f.map, "with --view: an occupancy map (map_server YAML) drawn on the floor")->group("Viewer");
}

std::vector<std::string> ViewArgs(const ViewFlags& f) {
    if (!f.on) return {};
    std::vector<std::string> args = {"--view", "--listen", f.listen, "--view-hold", fmt::format("{}", f.hold_s)};
    if (!f.map.empty()) args.insert(args.end(), {"--map", fs::absolute(f.map).string()});
    return args;
}

LiveView::LiveView(const ViewFlags& flags, const NetworkInfo& network, const std::string& title, bool quiet,
                   view::CommandFn on_command, double duration_s)
    : flags_(flags), quiet_(quiet) {
    view::ViewServerOptions o;
    o.listen = flags.listen;
    view::SceneInfo scene;
    scene.network = network;
    scene.title = title;
    scene.replay = static_cast<bool>(on_command);
    scene.duration_s = duration_s;
    if (!flags.map.empty()) scene.map = io::ReadOccupancyMap(flags.map);
    server_ = std::make_unique<view::ViewServer>(o, std::move(on_command));
    server_->SetScene(view::SceneJson(scene));
    // Always said (also with --quiet): the address is what the user needs.
    std::cerr << fmt::format("viewer: {} (open it in a browser)\n", server_->url());
}

LiveView::~LiveView() = default;

void LiveView::Publish(Stamp stamp_ns, const std::vector<Track>& tracks, const std::vector<Track>& people,
                       const std::vector<view::NodeRow>& nodes, bool playing) {
    // Stamp 0: a state before any output (the node table only).
    if (!any_ && stamp_ns != 0) first_ = stamp_ns, any_ = true;
    server_->Publish(view::StateJson(stamp_ns, any_ ? ToSeconds(stamp_ns - first_) : 0.0, tracks, people, nodes, playing));
}

void LiveView::Hold(const std::atomic<bool>& stop) const {
    if (flags_.hold_s == 0) return;
    {  // also with --quiet: where the page still is, and how to end it
        std::cerr << (flags_.hold_s < 0 ? fmt::format("viewer: the run is over; still serving {} until Ctrl-C\n", server_->url())
                                         : fmt::format("viewer: the run is over; serving {} {} s more\n", server_->url(), flags_.hold_s));
    }
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(0.0, flags_.hold_s)));
    while (!stop && (flags_.hold_s < 0 || Clock::now() < until)) std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

void LivePlayback::Advance() {
    const auto now = Clock::now();
    if (!started_) started_ = true, last_ = now;
    if (playing_) position_s_ += speed_ * std::chrono::duration<double>(now - last_).count();
    last_ = now;
}

void LivePlayback::WaitFor(double t_s) {
    std::unique_lock lock(mutex_);
    for (;;) {
        Advance();
        if (position_s_ >= t_s) return;
        const double wait_s = playing_ ? (t_s - position_s_) / speed_ : 0.1;
        changed_.wait_for(lock, std::chrono::duration<double>(std::min(wait_s, 0.1)));
    }
}

void LivePlayback::Command(const std::string& command, double value) {
    {
        std::lock_guard lock(mutex_);
        Advance();
        if (command == "play") {
            playing_ = true;
        } else if (command == "pause") {
            playing_ = false;
        } else if (command == "speed") {
            speed_ = std::clamp(value, 0.1, 16.0);
        } else if (command == "seek") {
            if (value > position_s_) position_s_ = value;
            else log::WarnLimited("view-seek-back", 5.0, "viewer: a run watched live cannot go back (to {:.1f} s); "
                                                        "replay its tracks.jsonl with percept view for that", value);
        }
    }
    changed_.notify_all();
}

bool LivePlayback::playing() const {
    std::lock_guard lock(mutex_);
    return playing_;
}

CameraRows::CameraRows(const NetworkInfo& network) {
    for (const auto& c : network.cameras) {
        order_.push_back(c.id);
        cameras_[c.id];
    }
}

void CameraRows::Count(const std::string& camera_id) {
    const auto it = cameras_.find(camera_id);
    if (it == cameras_.end()) return;
    const auto now = Clock::now();
    Camera& c = it->second;
    ++c.frames;
    c.last = now;
    c.recent.push_back(now);
    const auto from = now - std::chrono::seconds(1);
    c.recent.erase(c.recent.begin(), std::find_if(c.recent.begin(), c.recent.end(), [&](auto t) { return t >= from; }));
}

std::vector<view::NodeRow> CameraRows::Rows() const {
    const auto now = Clock::now();
    std::vector<view::NodeRow> rows;
    for (const auto& id : order_) {
        const Camera& c = cameras_.at(id);
        view::NodeRow r;
        r.name = id;
        r.cameras = {id};
        r.frames = c.frames;
        r.rate_hz = static_cast<double>(std::count_if(c.recent.begin(), c.recent.end(),
                                                      [&](auto t) { return t >= now - std::chrono::seconds(1); }));
        r.stale = c.frames > 0 && now - c.last > std::chrono::seconds(3);
        r.message = c.frames == 0 ? "no output yet" : "";
        rows.push_back(std::move(r));
    }
    return rows;
}

namespace {

std::atomic<bool> g_view_stop{false};
void OnViewStop(int) { g_view_stop = true; }

struct ViewCommandFlags {
    std::string tracks, network, scenario, recording, map, listen = "127.0.0.1:8090";
    double speed = 1.0;
    bool paused = false, quiet = false;
    double duration_s = 0;  // stop after this many seconds (0: until Ctrl-C); for tests
};

// The cameras to show: --network, --scenario, --recording, or the network.yaml beside the tracks.
NetworkInfo ViewNetwork(const ViewCommandFlags& o) {
    if (!o.network.empty()) return io::ReadNetworkYaml(o.network);
    if (!o.scenario.empty()) {
        sim::SimOptions so;
        so.labels = false;
        return sim::Simulator(sim::LoadScenario(FindScenario(o.scenario)), so).network();
    }
    if (!o.recording.empty()) return io::RecordingReader(o.recording).network();
    const fs::path beside = fs::path(o.tracks).parent_path() / "network.yaml";
    if (fs::is_regular_file(beside)) return io::ReadNetworkYaml(beside);
    return {};
}

// A finished run played back: the line due at the playback position is the page's state.
class Replay {
public:
    explicit Replay(std::vector<io::TrackStreamRecord> records) : records_(std::move(records)) {
        duration_s_ = records_.empty() ? 0 : ToSeconds(records_.back().stamp_ns - records_.front().stamp_ns);
    }
    double duration_s() const { return duration_s_; }
    void Command(const std::string& cmd, double value) {
        std::lock_guard lock(mutex_);
        if (cmd == "play") {
            if (t_ >= duration_s_) t_ = 0;
            playing_ = true;
        } else if (cmd == "pause") {
            playing_ = false;
        } else if (cmd == "seek") {
            t_ = std::clamp(value, 0.0, duration_s_);
        } else if (cmd == "speed") {
            speed_ = std::clamp(value, 0.1, 16.0);
        }
        changed_ = true;
    }
    void Run(view::ViewServer& server, bool playing, double speed, double stop_after_s) {
        {
            std::lock_guard lock(mutex_);
            playing_ = playing;
            speed_ = speed;
        }
        const auto start = Clock::now();
        auto last = start;
        std::size_t shown = records_.size();
        while (!g_view_stop && (stop_after_s <= 0 || Clock::now() - start < std::chrono::duration<double>(stop_after_s))) {
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
            const auto now = Clock::now();
            std::size_t at;
            bool playing_now, force;
            double t;
            {
                std::lock_guard lock(mutex_);
                if (playing_) t_ = std::min(duration_s_, t_ + speed_ * std::chrono::duration<double>(now - last).count());
                if (t_ >= duration_s_) playing_ = false;
                last = now;
                t = t_;
                playing_now = playing_;
                force = changed_;
                changed_ = false;
            }
            if (records_.empty()) continue;
            const Stamp due = records_.front().stamp_ns + static_cast<Stamp>(t * 1e9);
            const auto it = std::upper_bound(records_.begin(), records_.end(), due,
                                             [](Stamp s, const io::TrackStreamRecord& r) { return s < r.stamp_ns; });
            at = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - records_.begin() - 1));
            if (at == shown && !force) continue;
            shown = at;
            const auto& r = records_[at];
            server.Publish(view::StateJson(r.stamp_ns, ToSeconds(r.stamp_ns - records_.front().stamp_ns), r.tracks, r.people, {},
                                           playing_now));
        }
    }

private:
    std::vector<io::TrackStreamRecord> records_;
    double duration_s_ = 0;
    std::mutex mutex_;
    double t_ = 0, speed_ = 1;
    bool playing_ = true, changed_ = true;
};

std::vector<io::TrackStreamRecord> ReadTracks(const fs::path& file) {
    if (!fs::is_regular_file(file)) PERCEPT_THROW("{} is not a file", file.string());
    std::ifstream in(file);
    if (!in) PERCEPT_THROW("cannot read {}", file.string());
    std::vector<io::TrackStreamRecord> out;
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty()) continue;
        if (line.size() > (16u << 20)) PERCEPT_THROW("{}:{}: a line over 16 MB", file.string(), n);
        try {
            out.push_back(io::ParseTrackStreamLine(line));
        } catch (const Error& e) {
            PERCEPT_THROW("{}:{}: {}", file.string(), n, e.what());
        }
        if (out.size() > 1 && out.back().stamp_ns < out[out.size() - 2].stamp_ns)
            PERCEPT_THROW("{}:{}: stamps go back in time (a track stream is in stamp order)", file.string(), n);
    }
    if (out.empty()) PERCEPT_THROW("{} holds no track stream line", file.string());
    return out;
}

int RunViewCommand(const ViewCommandFlags& o) {
    if (o.tracks.empty() && !o.recording.empty()) {  // the main job on the recording, watched live
        ViewFlags v;
        v.listen = o.listen;
        v.map = o.map;
        v.hold_s = o.duration_s > 0 ? 0 : -1;
        return RunRecordingView(o.recording, v);
    }
    if (o.tracks.empty()) PERCEPT_THROW("give --tracks FILE (a tracks.jsonl of percept run, demo or master) or --recording DIR");
    if (!(o.speed >= 0.1 && o.speed <= 16)) PERCEPT_THROW("--speed must be in 0.1..16");
    Replay replay(ReadTracks(o.tracks));
    view::SceneInfo scene;
    scene.network = ViewNetwork(o);
    scene.replay = true;
    scene.duration_s = replay.duration_s();
    scene.title = fmt::format("replay of {}", o.tracks);
    if (!o.map.empty()) scene.map = io::ReadOccupancyMap(o.map);
    view::ViewServerOptions vo;
    vo.listen = o.listen;
    view::ViewServer server(vo, [&](const std::string& cmd, double value) { replay.Command(cmd, value); });
    server.SetScene(view::SceneJson(scene));
    std::signal(SIGINT, OnViewStop);
    std::signal(SIGTERM, OnViewStop);
    std::cerr << fmt::format("viewer: {} replays {} ({:.1f} s, {} camera(s)); Ctrl-C to stop\n", server.url(), o.tracks,
                             replay.duration_s(), scene.network.cameras.size());
    replay.Run(server, !o.paused, o.speed, o.duration_s);
    if (!o.quiet) {
        const auto s = server.stats();
        std::cerr << fmt::format("viewer: {} page(s) served, {} states sent\n", s.connected, s.sent);
    }
    return kOk;
}

}  // namespace

void AddViewCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<ViewCommandFlags>();
    CLI::App* cmd = app.add_subcommand("view", "Replay a finished run's tracks.jsonl in the live viewer's page, with play, "
                                               "pause and seek (docs/viewer.md). For a live view, give --view to demo, run "
                                               "or master.");
    cmd->add_option("--tracks", o->tracks, "tracks.jsonl of percept run, demo or master");
    cmd->add_option("--network", o->network, "the cameras to draw: a network.yaml (default: the one beside --tracks)");
    cmd->add_option("--scenario", o->scenario, "or a scenario's cameras");
    cmd->add_option("--recording", o->recording, "a recording: with --tracks, its cameras; alone, the main job runs on it "
                                                 "at the recorded speed, watched live (outputs in out/view)");
    cmd->add_option("--listen", o->listen, "HOST:PORT to serve on (0.0.0.0:PORT opens it to the LAN)")->capture_default_str();
    cmd->add_option("--map", o->map, "an occupancy map (map_server YAML) drawn on the floor");
    cmd->add_option("--speed", o->speed, "playback rate")->capture_default_str();
    cmd->add_flag("--paused", o->paused, "start paused");
    cmd->add_option("--duration", o->duration_s, "stop serving after this many seconds (0: until Ctrl-C)")->capture_default_str();
    cmd->add_flag("--quiet", o->quiet, "no summary at the end");
    cmd->callback([&run, o] { run = [o] { return RunViewCommand(*o); }; });
}

}  // namespace percept::apps
