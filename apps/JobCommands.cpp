// percept demo and percept run: the main job (docs/pipeline.md) on the simulated office, or on
// any recording.
#include "Commands.hpp"
#include "Job.hpp"
#include "Paths.hpp"

#include "percept/core/Error.hpp"
#include "percept/eval/SimSource.hpp"
#include "percept/io/Recording.hpp"
#include "percept/sim/Simulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

// Options both commands share.
struct JobFlags {
    std::string config, out, estimator;
    double track_rate_hz = 30;
    int snapshots = 3, reference = 0;
    bool deterministic = false, quiet = false;
    ViewFlags view;
};

void AddJobFlags(CLI::App* cmd, JobFlags& f) {
    cmd->add_option("--config", f.config, "pipeline YAML (see config/pipeline.yaml; absent keys keep the defaults)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", f.out, "output folder")->capture_default_str();
    cmd->add_option("--estimator", f.estimator, "2D pose estimator, overrides the config: oracle, movenet or posenet")
        ->check(CLI::IsMember({"oracle", "movenet", "posenet"}));
    cmd->add_option("--track-rate", f.track_rate_hz, "tracks.jsonl lines per second at most")->capture_default_str();
    cmd->add_option("--snapshots", f.snapshots, "moments drawn in snapshots.png (0: none)")->capture_default_str();
    cmd->add_option("--reference", f.reference, "index of the camera scored when there is ground truth")
        ->capture_default_str();
    cmd->add_flag("--deterministic", f.deterministic, "one thread, frames in order (identical runs)");
    cmd->add_flag("--quiet", f.quiet, "no progress");
    AddViewFlags(cmd, f.view);
}

pipeline::PipelineConfig Config(const JobFlags& f) {
    pipeline::PipelineConfig c = f.config.empty() ? pipeline::PipelineConfig{} : pipeline::LoadPipelineConfig(f.config);
    if (!f.estimator.empty()) c.estimator = f.estimator;
    if (f.deterministic) c.deterministic = true;
    return c;
}

JobOptions Options(const JobFlags& f, const std::string& name) {
    if (f.reference < 0) PERCEPT_THROW("--reference must be >= 0");
    if (f.snapshots < 0 || f.snapshots > 20) PERCEPT_THROW("--snapshots must be in 0..20");
    JobOptions o;
    o.out_dir = f.out;
    o.track_rate_hz = f.track_rate_hz;
    o.snapshots = f.snapshots;
    o.reference_camera = static_cast<std::size_t>(f.reference);
    o.quiet = f.quiet;
    o.name = name;
    o.view = f.view;
    return o;
}

struct DemoFlags {
    JobFlags job;
    std::string scenario = "office-4cam";
    double duration_s = 0;
    bool network = false;
};

int Demo(const DemoFlags& d) {
    if (d.network) {
        if (d.job.deterministic) PERCEPT_THROW("--deterministic is for the one-process run, not --network");
        return RunNetworkDemo({d.scenario, d.job.config, d.job.estimator, d.job.out, d.duration_s, 0, d.job.quiet, d.job.view});
    }
    sim::Scenario scenario = sim::LoadScenario(FindScenario(d.scenario));
    if (d.duration_s < 0) PERCEPT_THROW("--duration must be >= 0");
    if (d.duration_s > 0) scenario.duration_s = std::min(scenario.duration_s, d.duration_s);
    const pipeline::PipelineConfig config = Config(d.job);
    if ((config.estimator == "posenet" || config.estimator == "movenet") && !scenario.lights && config.skeleton_source == "rgb")
        PERCEPT_THROW("scenario '{}' is dark (no color images): {} cannot run on it; use --estimator oracle, or skeletons "
                      "from depth (skeleton: {{source: depth}} in --config, e.g. config/skeleton-depth.yaml)",
                      scenario.name, config.estimator);
    const std::string name = scenario.name;
    const std::string skeletons = config.skeleton_source == "depth" ? "skeletons from depth (no 2D estimator)"
                                  : config.skeleton_source == "both" ? "estimator " + config.estimator + " and skeletons from depth"
                                                                     : "estimator " + config.estimator;
    if (!d.job.quiet)
        std::cerr << fmt::format("demo: '{}', {} cameras, {:.0f} s, {}, into {}\n", name, scenario.cameras.size(),
                                 scenario.duration_s, skeletons, d.job.out);
    sim::SimOptions so;
    so.labels = false;
    sim::Simulator simulator(std::move(scenario), so);
    eval::SimSource source(simulator);
    const WorldTruth truth = [&](Stamp true_ns) -> std::optional<GroundTruthFrame> {
        return simulator.TruthAt(ToSeconds(true_ns - sim::kEpochNs));
    };
    return RunJob(source, config, Options(d.job, name), truth);
}

struct RunFlags {
    JobFlags job;
    std::string recording;
};

int Run(const RunFlags& r) {
    // A missing or corrupt image skips its frame (counted in metrics.json), as docs/recording.md says.
    io::RecordingReaderOptions ro;
    ro.skip_unreadable = true;
    io::RecordingReader reader(r.recording, ro);
    const pipeline::PipelineConfig config = Config(r.job);
    if (config.estimator == "oracle") {
        bool any = false;
        for (const auto& c : reader.network().cameras) any = any || !reader.ReadCameraTruth(c.id).empty();
        if (!any)
            PERCEPT_THROW("the oracle estimator needs ground truth and recording {} has none: use --estimator posenet",
                          r.recording);
    }
    std::vector<GroundTruthFrame> truth;
    if (reader.HasGroundTruth()) truth = reader.ReadGroundTruth();
    std::sort(truth.begin(), truth.end(), [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
    // The recorded truth nearest in time (within 50 ms).
    const WorldTruth world = [&](Stamp t) -> std::optional<GroundTruthFrame> {
        if (truth.empty()) return std::nullopt;
        auto it = std::lower_bound(truth.begin(), truth.end(), t, [](const auto& f, Stamp s) { return f.stamp_ns < s; });
        if (it == truth.end() || (it != truth.begin() && t - std::prev(it)->stamp_ns < it->stamp_ns - t)) --it;
        if (std::abs(it->stamp_ns - t) > 50'000'000) return std::nullopt;
        return *it;
    };
    pipeline::RecordingSource source(reader);
    return RunJob(source, config, Options(r.job, reader.network().name.empty() ? r.recording : reader.network().name),
                  truth.empty() ? WorldTruth{} : world);
}

}  // namespace

int RunRecordingView(const std::string& recording, const ViewFlags& view) {
    RunFlags r;
    r.recording = recording;
    r.job.out = "out/view";
    r.job.view = view;
    r.job.view.on = true;
    return Run(r);
}

void AddDemoCommand(CLI::App& app, Runner& run) {
    auto d = std::make_shared<DemoFlags>();
    d->job.out = "out/demo";
    CLI::App* cmd = app.add_subcommand(
        "demo", "The main job on a simulated camera network (default: office-4cam, 4 asynchronous Kinect v2, 3 people): "
                "2D pose per camera, lifting, multi-view tracking with one UKF per joint. Writes tracks.jsonl, "
                "metrics.json (with accuracy against the ground truth), top_view.png and snapshots.png.");
    cmd->add_option("--scenario", d->scenario, "scenario name or YAML file")->capture_default_str();
    cmd->add_option("--duration", d->duration_s, "seconds to run (0: the whole scenario)")->capture_default_str()->check(Seconds());
    cmd->add_flag("--network", d->network, "run it as a camera network on this machine: a 'percept master' and one "
                                           "'percept node' process per camera over DDS loopback, in real time "
                                           "(tracks.jsonl and metrics.json from the master; docs/network.md)");
    AddJobFlags(cmd, d->job);
    cmd->callback([&run, d] { run = [d] { return Demo(*d); }; });
}

void AddRunCommand(CLI::App& app, Runner& run) {
    auto r = std::make_shared<RunFlags>();
    r->job.out = "out/run";
    CLI::App* cmd = app.add_subcommand(
        "run", "The main job on a recording (real or simulated, docs/recording.md); the same outputs as 'percept demo'; "
               "accuracy is scored when the recording has ground truth.");
    cmd->add_option("--recording", r->recording, "recording folder")->required()->check(CLI::ExistingDirectory);
    AddJobFlags(cmd, r->job);
    cmd->callback([&run, r] { run = [r] { return Run(*r); }; });
}

}  // namespace percept::apps
