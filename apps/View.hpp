#pragma once
// The live viewer from the commands' side (docs/viewer.md): --view on demo, run and master, and
// `percept view`, which replays a finished run's tracks.jsonl in the same page.

#include "percept/core/Camera.hpp"
#include "percept/core/Track.hpp"
#include "percept/view/ViewServer.hpp"
#include "percept/view/ViewState.hpp"

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace percept::apps {

struct ViewFlags {
    bool on = false;
    std::string listen = "127.0.0.1:8090";
    double hold_s = -1;  ///< after the run: serve this many more seconds (-1: until Ctrl-C)
    std::string map;     ///< an occupancy map (map_server YAML) drawn on the floor
};

/// --view, --listen, --view-hold.
void AddViewFlags(CLI::App* cmd, ViewFlags& f);
/// The same as arguments for a child `percept master` (empty when the view is off).
std::vector<std::string> ViewArgs(const ViewFlags& f);

/// A viewer fed by a running job: the scene once, then a state per Publish.
class LiveView {
public:
    /// Starts the server (prints its address on stderr unless quiet). Throws percept::Error
    /// when it cannot (address in use, page or three.js missing).
    /// With `on_command`, the page shows play / pause / seek / speed (a run replayed live,
    /// `duration_s` long) and its commands come there.
    LiveView(const ViewFlags& flags, const NetworkInfo& network, const std::string& title, bool quiet,
             view::CommandFn on_command = {}, double duration_s = 0);
    ~LiveView();
    void Publish(Stamp stamp_ns, const std::vector<Track>& tracks, const std::vector<Track>& people,
                 const std::vector<view::NodeRow>& nodes, bool playing = true);
    /// After the run: keeps serving for --view-hold seconds, or until `stop` (Ctrl-C).
    void Hold(const std::atomic<bool>& stop) const;
    view::ViewServer& server() { return *server_; }

private:
    ViewFlags flags_;
    bool quiet_;
    std::unique_ptr<view::ViewServer> server_;
    Stamp first_ = 0;
    bool any_ = false;
};

/// The recorded speed of a run watched live, with the page's play, pause, speed and seek (a
/// seek forward runs the frames in between as fast as they go; a run cannot go back).
class LivePlayback {
public:
    /// Blocks until the frame `t_s` seconds after the first is due (any thread).
    void WaitFor(double t_s);
    void Command(const std::string& command, double value);
    bool playing() const;

private:
    void Advance();  // with mutex_ held
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    bool started_ = false, playing_ = true;
    double speed_ = 1, position_s_ = 0;
    std::chrono::steady_clock::time_point last_{};
};

/// Node rows for a one-process run: one "node" per camera, from the outputs the master
/// processed (rate over the last second; stale after 3 s without one).
class CameraRows {
public:
    explicit CameraRows(const NetworkInfo& network);
    void Count(const std::string& camera_id);
    std::vector<view::NodeRow> Rows() const;

private:
    struct Camera {
        std::uint64_t frames = 0;
        std::vector<std::chrono::steady_clock::time_point> recent;
        std::chrono::steady_clock::time_point last{};
    };
    std::vector<std::string> order_;
    std::map<std::string, Camera> cameras_;
};

}  // namespace percept::apps
