#include "percept/eval/Experiment.hpp"

#include "percept/core/Error.hpp"
#include "percept/eval/SimSource.hpp"
#include "percept/pipeline/Pipeline.hpp"
#include "percept/sim/Scenario.hpp"

#include <fmt/format.h>

#include <chrono>
#include <map>
#include <mutex>
#include <optional>

namespace percept::eval {
namespace {

using Clock = std::chrono::steady_clock;

struct Method {
    std::string name;
    track::TrackOutputOptions options;
};

std::vector<Method> Methods(const ExperimentConfig& c) {
    std::vector<Method> m{{"UKF", {}}};
    for (std::size_t k : c.maf_windows) {
        track::TrackOutputOptions o;
        o.joints = track::JointOutput::kMovingAverage;
        o.maf_window = k;
        m.push_back({fmt::format("MAF_{}", k), o});
    }
    if (c.view_average) {
        track::TrackOutputOptions o;
        o.joints = track::JointOutput::kViewAverage;
        m.push_back({"single-view average", o});
    }
    if (c.alpha_beta) {
        track::TrackOutputOptions o;
        o.joints = track::JointOutput::kAlphaBeta;
        m.push_back({"alpha-beta", o});
    }
    return m;
}

}  // namespace

ExperimentResult RunExperiment(const ExperimentConfig& config, const std::function<void(const std::string&)>& progress) {
    auto say = [&](const std::string& s) {
        if (progress) progress(s);
    };
    sim::Scenario scenario = sim::LoadScenario(config.scenario);
    if (config.duration_s > 0) scenario.duration_s = config.duration_s;
    ExperimentResult result;
    result.scenario_name = scenario.name;
    result.duration_s = scenario.duration_s;
    sim::SimOptions so;
    so.labels = false;
    sim::Simulator simulator(std::move(scenario), so);
    const NetworkInfo network = config.rgb_only ? pipeline::ColorOnly(simulator.network()) : simulator.network();
    PERCEPT_ENSURE(config.reference_camera < network.cameras.size(), "reference camera {} of {} cameras",
                   config.reference_camera, network.cameras.size());
    for (int n : config.camera_counts) {
        PERCEPT_ENSURE(n >= 1 && n <= static_cast<int>(network.cameras.size()),
                       "the scenario has {} cameras; cannot evaluate with {}", network.cameras.size(), n);
        PERCEPT_ENSURE(!config.rgb_only || n >= 2, "RGB-only cameras need 2 or more per setting to triangulate, not {}", n);
    }

    // 1. Render once, run the nodes, keep their outputs and the truth.
    say(fmt::format("rendering {} frames of '{}' ({} cameras, {:.0f} s) and running the nodes", simulator.FrameCount(),
                    result.scenario_name, network.cameras.size(), result.duration_s));
    pipeline::PipelineConfig pc = config.pipeline;
    pc.deterministic = true;
    pc.people_detection = false;  // the skeleton experiment does not use people detections
    const auto t0 = Clock::now();
    std::vector<NodeOutput> outputs;
    const std::string ref_id = network.cameras[config.reference_camera].id;
    TruthLog truth(ref_id, config.eval.min_visible_joints);
    eval::SimSource sim_source(simulator);
    std::optional<pipeline::ColorOnlySource> color_only;
    if (config.rgb_only) color_only.emplace(sim_source);
    pipeline::FrameSource& source = color_only ? static_cast<pipeline::FrameSource&>(*color_only) : sim_source;
    pipeline::RunHooks hooks;
    hooks.on_frame = [&](const pipeline::SourceFrame& f) {
        if (f.truth) truth.Add(f.frame.camera_id, *f.truth);
    };
    const auto run = pipeline::RunNodes(source, pc, [&](NodeOutput o) { outputs.push_back(std::move(o)); }, hooks);
    result.frames = run.frames;
    result.render_seconds = std::chrono::duration<double>(Clock::now() - t0).count();

    // 2. The master on each camera subset, all methods scored at every reference-camera frame.
    const auto methods = Methods(config);
    const auto t1 = Clock::now();
    for (int n : config.camera_counts) {
        say(fmt::format("master with {} camera(s)", n));
        std::set<std::string> used;
        for (int i = 0; i < n; ++i) used.insert(network.cameras[static_cast<std::size_t>(i)].id);
        used.insert(ref_id);  // the reference camera is always among them
        while (static_cast<int>(used.size()) > n) {
            for (auto it = used.rbegin(); it != used.rend(); ++it)
                if (*it != ref_id) {
                    used.erase(std::next(it).base());
                    break;
                }
        }
        pipeline::PipelineConfig mc = pc;
        mc.tracker.maf_windows = config.maf_windows;
        mc.tracker.keep_view_samples = config.view_average;
        mc.tracker.keep_alpha_beta = config.alpha_beta;
        std::vector<PoseEvaluator> evaluators(methods.size(), PoseEvaluator(config.eval));
        const CameraInfo* ref_cam = network.Find(ref_id);
        const WorldTruthAt world = [&](Stamp true_ns) {
            return std::optional<GroundTruthFrame>(simulator.TruthAt(ToSeconds(true_ns - sim::kEpochNs)));
        };
        auto on_processed = [&](const NodeOutput& out, const track::SkeletonTracker& tracker) {
            const auto rt = TruthForOutput(truth, out, world, &used);
            if (!rt) return;
            const TruthInstant ti = rt->Instant(ref_cam, out.T_world_cam);
            for (std::size_t m = 0; m < methods.size(); ++m) evaluators[m].Add(tracker.Tracks(methods[m].options), ti);
        };
        pipeline::Master master(network, mc, on_processed);
        for (const auto& o : outputs)
            if (used.count(o.camera_id)) master.Push(o);
        master.Finish();
        result.settings.push_back({n, master.tracker().stats(), master.stats()});
        for (std::size_t m = 0; m < methods.size(); ++m) {
            MethodResult r;
            r.method = methods[m].name;
            r.cameras = n;
            r.mpjpe_m = evaluators[m].mpjpe_m();
            r.reprojection_px = evaluators[m].reprojection_px();
            r.mot = evaluators[m].mot();
            result.results.push_back(std::move(r));
        }
    }
    result.master_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
    return result;
}

std::string MarkdownReport(const ExperimentResult& r, const ExperimentConfig& c) {
    std::string s;
    s += fmt::format("# Results: multi-view, multi-person 3D pose tracking on `{}`\n\n", r.scenario_name);
    s += fmt::format("Made by `{}` (deterministic: the same numbers on every machine). Metrics: docs/pipeline.md.\n\n",
                     c.command);
    s += fmt::format("Scenario `{}`, {:.0f} s, estimator `{}`, scored at every frame of camera {} "
                     "(reference), {} camera frames rendered.{}\n\n",
                     r.scenario_name, r.duration_s, c.pipeline.estimator, c.reference_camera, r.frames,
                     c.rgb_only ? fmt::format(" **RGB-only cameras** (2D skeletons triangulated by the master; joint "
                                              "updates {}).", c.pipeline.tracker.bearing_update ? "bearing-only, per view"
                                                                                                 : "with the triangulated joints")
                                : std::string());
    s += "| cameras | method | MPJPE (mm) | reprojection (px) | MOTA | MOTP (mm) | ID switches (after absence) | misses | false pos. |\n";
    s += "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& m : r.results)
        s += fmt::format("| {} | {} | {:.1f} ± {:.1f} | {:.2f} ± {:.2f} | {:.3f} | {:.1f} | {} ({}) | {} | {} |\n", m.cameras,
                         m.method, 1000 * m.mpjpe_m.all.mean, 1000 * m.mpjpe_m.all.Std(), m.reprojection_px.all.mean,
                         m.reprojection_px.all.Std(), m.mot.Mota(), 1000 * m.mot.MotpM(), m.mot.id_switches,
                         m.mot.id_switches_after_absence, m.mot.misses, m.mot.false_positives);
    s += fmt::format("\n{} ground-truth person-instants scored per setting (people some camera of the setting sees "
                     "with ≥ {} joints); a track is matched to a person within {:.2f} m (chest).\n",
                     r.results.empty() ? 0 : r.results.back().mot.ground_truth, c.eval.min_visible_joints,
                     c.eval.match_threshold_m);
    s += "\n| cameras | tracks created | confirmed tracks re-acquired | duplicates merged | skeletons not starting a track | joints gated out |\n";
    s += "|---|---|---|---|---|---|\n";
    for (const auto& st : r.settings)
        s += fmt::format("| {} | {} | {} | {} | {} | {} |\n", st.cameras, st.tracker.tracks_created,
                         st.tracker.tracks_reacquired, st.tracker.tracks_merged, st.tracker.not_started,
                         st.tracker.rejected_joints);
    // Per-joint reprojection error (the seed's Table 4.1 metric), one table per camera count.
    std::map<int, std::vector<const MethodResult*>> by_cams;
    for (const auto& m : r.results) by_cams[m.cameras].push_back(&m);
    for (const auto& [n, ms] : by_cams) {
        s += fmt::format("\nPer-joint reprojection error on the reference camera, {} camera(s), px (mean ± std):\n\n", n);
        s += "| joint |";
        for (const auto* m : ms) s += " " + m->method + " |";
        s += "\n|---|";
        for (std::size_t i = 0; i < ms.size(); ++i) s += "---|";
        s += "\n";
        for (int j = 0; j < kNumJoints; ++j) {
            s += fmt::format("| {} |", JointName(static_cast<Joint>(j)));
            for (const auto* m : ms) {
                const auto& st = m->reprojection_px.joint[static_cast<std::size_t>(j)];
                s += st.n ? fmt::format(" {:.2f} ± {:.2f} |", st.mean, st.Std()) : " – |";
            }
            s += "\n";
        }
    }
    s += "\n## Other results\n\n"
         "- The same table with the oracle calibrated on a real detector (OpenPose on the Shelf benchmark: noise "
         "relative to the person's size, gross errors, missed people; config/oracle-shelf.yaml): "
         "[results-oracle-shelf.md](results-oracle-shelf.md).\n"
         "- The main job on real detections (Shelf, 5 RGB cameras, PCP): [results-shelf.md](results-shelf.md); 2D "
         "pose on real photos: [results-pose2d.md](results-pose2d.md) (MoveNet), "
         "[results-pose2d-posenet.md](results-pose2d-posenet.md) (PoseNet).\n"
         "- Every camera RGB-only (2D skeletons triangulated by the master, bearing-only joint updates): "
         "[results-rgb.md](results-rgb.md) (`percept eval --rgb-only --cameras 2,4 --duration 0 --out "
         "docs/results-rgb.md`).\n"
         "- People detection and the people tracker: [results-people.md](results-people.md) "
         "(`percept eval --people --duration 0 --out docs/results-people.md`).\n- Fallen-person detection from a "
         "patrolling robot, per stage and over whole patrols: [results-fall.md](results-fall.md) (`percept fall eval "
         "--out docs/results-fall.md`).\n";
    return s;
}

}  // namespace percept::eval
