#pragma once
/// The simulated RGB-D camera network: renders every camera's frames of a scenario in the order
/// of their true capture times, with ground truth, as a stream (Next) or as a recording
/// (WriteRecording).
///
/// Timing: camera c captures at phase_c + k / rate_c plus Gaussian jitter; a frame may be
/// dropped (its number is then missing from the stream); its stamp is the capture time on the
/// camera's clock (true time + the camera's clock offset). Simulation time starts at
/// kEpochNs so that stamps stay positive. Every frame is a pure function of the scenario, the
/// camera and the frame number, so runs are bit-for-bit repeatable and cameras can be rendered
/// in parallel.

#include "percept/core/Frame.hpp"
#include "percept/core/GroundTruth.hpp"
#include "percept/io/Recording.hpp"
#include "percept/sim/Renderer.hpp"
#include "percept/sim/Scenario.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace percept::sim {

constexpr Stamp kEpochNs = 1'000'000'000;  ///< simulation time 0 as a stamp

/// One rendered frame and its ground truth.
struct SimFrame {
    Frame frame;
    CameraTruthFrame truth;
};

struct SimOptions {
    bool labels = true;  ///< render part/person label images into the truth
};

class Simulator {
public:
    /// Throws percept::Error when a camera sees nothing within its range.
    explicit Simulator(Scenario scenario, SimOptions options = {});
    ~Simulator();

    const Scenario& scenario() const { return scenario_; }
    /// The cameras as a recording describes them.
    const NetworkInfo& network() const { return network_; }
    /// Number of frames the run produces (all cameras, dropped frames excluded).
    std::size_t FrameCount() const { return events_.size(); }

    /// The next frame in true capture order, or nullopt at the end.
    std::optional<SimFrame> Next();
    /// One capture of the run: which camera, which frame, when (seconds of simulation time).
    struct Capture {
        double t_s;
        std::size_t camera;
        std::int64_t index;
    };
    /// The next capture without rendering it (render it with RenderInto, on any thread), or
    /// nullopt at the end. Shares the position of Next().
    std::optional<Capture> NextCapture();
    void Rewind() { next_event_ = 0; }

    /// Everyone in the scene at true time t (seconds from the start), world frame.
    GroundTruthFrame TruthAt(double t_s) const;
    /// The robot's true pose (T_world_base) at t, or the pose its odometry reports (with drift).
    Isometry3d RobotPose(double t_s, bool estimated = false) const;
    /// The scene's occupancy map.
    OccupancyGrid Map() const { return scenario_.scene.Map(); }

    struct WriteStats {
        std::size_t frames = 0;
        double seconds = 0;
    };
    /// Writes the whole run as a recording (docs/recording.md) with ground truth, rendering
    /// cameras on `threads` threads (0: one per core). `progress(done, total)` is called now and
    /// then from the calling thread.
    WriteStats WriteRecording(const std::filesystem::path& dir,
                              const io::RecordingWriterOptions& options, int threads = 0,
                              const std::function<void(std::size_t, std::size_t)>& progress = {});

    /// Renders frame `index` of camera `camera` at true time t (exposed for tests and benchmarks).
    SimFrame Render(std::size_t camera, std::int64_t index, double t_s) const;
    /// The same into `out`, reusing its image buffers (no allocation once they have grown).
    void RenderInto(std::size_t camera, std::int64_t index, double t_s, SimFrame& out) const;

private:
    struct Event {
        double t;
        std::size_t camera;
        std::int64_t index;
    };
    struct CameraRuntime;

    /// A person at one instant: their surface and joints (empty parts when absent), fallen or not.
    struct PersonNow {
        BodyState body;
        bool fallen = false;
    };
    std::vector<Drawable> PeopleAt(double t_s, std::vector<PersonNow>* states) const;
    Isometry3d CameraPose(std::size_t camera, double t_s) const;

    Scenario scenario_;
    SimOptions options_;
    NetworkInfo network_;
    std::vector<Motion> motions_;
    std::vector<Drawable> scene_items_;
    std::vector<std::unique_ptr<CameraRuntime>> cameras_;
    std::vector<Event> events_;
    std::size_t next_event_ = 0;
    // Robot patrol timeline: per leg, start time, turn end, drive end.
    struct Leg {
        double t0, t_turned, t1;
        Eigen::Vector2d from, to;
        double yaw_from, yaw_to, dist0;
    };
    std::vector<Leg> legs_;
    double cycle_s_ = 0, cycle_dist_ = 0;
};

}  // namespace percept::sim
