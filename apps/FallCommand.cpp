// percept fall: fallen-person detection from a patrolling robot (single-view detector, map
// verification, multi-view validation) on a simulated patrol or a recording; `percept fall
// train` trains the three models percept ships; `percept fall eval` writes the results tables.
#include "Commands.hpp"
#include "Paths.hpp"

#include "percept/core/Error.hpp"
#include "percept/io/PointCloudIo.hpp"
#include "percept/eval/FallExperiment.hpp"
#include "percept/fall/FallPipeline.hpp"
#include "percept/sim/Scenario.hpp"
#include "percept/sim/Simulator.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPatchFile = "fall_patch_svm.yaml";
constexpr const char* kClusterFile = "fall_cluster_svm.yaml";
constexpr const char* kBaselineFile = "fall_baseline_forest.yaml";

struct Options {
    std::string scenario = "home-patrol", recording, models, out, out_dir;
    std::vector<std::string> clusters;  // fall classify
    bool floor_frame = false, json = false;
    int patrols = 1, eval_patrols = 4, frame_step = 2, scenes = 60, test_scenes = 30, views = 5;
    unsigned long long first_seed = 1, test_seed = 1001;
    double duration_s = 0;
    bool no_map = false, no_grid_search = false, skip_patrols = false, odometry = false;
    std::vector<std::string> families = {"open", "cluttered", "negatives"};
    fall::FallDetectorConfig detector;  ///< --stride, --max-cluster-length
};

train::FallModels LoadModels(const std::string& dir) {
    auto find = [&](const char* name) {
        return dir.empty() ? nn::FindModelFile(fs::path("percept") / name) : fs::path(dir) / name;
    };
    train::FallModels m;
    m.patch = std::make_shared<fall::FallModel>(fall::FallModel::Load(find(kPatchFile), fall::ModelKind::kPatch));
    m.cluster = std::make_shared<fall::FallModel>(fall::FallModel::Load(find(kClusterFile), fall::ModelKind::kCluster));
    const fs::path b = find(kBaselineFile);
    if (fs::exists(b)) m.baseline = std::make_shared<fall::FallModel>(fall::FallModel::Load(b, fall::ModelKind::kBaseline));
    return m;
}

nlohmann::json ToJson(const fall::ConfirmedFall& f) {
    return {{"x", f.location.x()}, {"y", f.location.y()}, {"confirmed_s", ToSeconds(f.confirmed_ns - sim::kEpochNs)},
            {"first_s", ToSeconds(f.first_ns - sim::kEpochNs)}, {"last_s", ToSeconds(f.last_ns - sim::kEpochNs)},
            {"detections", f.detections}, {"rate_hz", f.rate_hz}};
}

std::vector<train::SceneFamily> Families(const std::vector<std::string>& names) {
    std::vector<train::SceneFamily> out;
    for (const auto& n : names) {
        train::SceneFamily f;
        if (!train::ParseSceneFamily(n, f)) PERCEPT_THROW("unknown scene family '{}' (open, cluttered, negatives)", n);
        out.push_back(f);
    }
    return out;
}

// Progress on the terminal: in-place messages share one line.
eval::FallProgress TerminalProgress() {
    auto in_line = std::make_shared<bool>(false);
    return [in_line](const std::string& s, bool in_place) {
        if (in_place) {
            std::cout << s << '\r' << std::flush;
        } else {
            if (*in_line) std::cout << '\n';
            std::cout << s << '\n';
        }
        *in_line = in_place;
    };
}

train::FallDataConfig DataConfig(const Options& o) {
    train::FallDataConfig dc;
    dc.views = o.views;
    dc.detector = o.detector;
    return dc;
}

train::FallTrainingConfig TrainingConfig(const Options& o) {
    train::FallTrainingConfig cfg;
    cfg.patch_svm.grid_search = cfg.cluster_svm.grid_search = !o.no_grid_search;
    cfg.detector = o.detector;
    return cfg;
}

// The patrol settings `percept fall` and `fall eval` share (frame step, detector, duration).
eval::PatrolConfig PatrolSettings(const Options& o) {
    eval::PatrolConfig pc;
    pc.frame_step = o.frame_step;
    pc.detector = o.detector;
    pc.duration_s = o.duration_s;
    return pc;
}

int Patrol(const Options& o) {
    const train::FallModels models = LoadModels(o.models);
    nlohmann::json out = nlohmann::json::array();
    if (!o.recording.empty()) {
        eval::RecordingPatrolConfig rc;
        rc.frame_step = o.frame_step;
        rc.use_map = !o.no_map;
        rc.detector = o.detector;
        const auto r = eval::RunFallRecording(o.recording, models, rc, [](const fall::ConfirmedFall& c) {
            std::cout << "fallen person at " << ToJson(c).dump() << '\n';
        });
        std::cout << fmt::format("{}: {} frames processed of {} read ({} cameras), {} detections, {} rejected by the map; "
                                 "fallen people reported: {}\n",
                                 o.recording, r.frames, r.frames_read, r.frames_per_camera.size(), r.detections,
                                 r.map_rejected, r.reports.size());
        nlohmann::json j = {{"recording", o.recording}, {"frames", r.frames},           {"frames_read", r.frames_read},
                            {"detections", r.detections}, {"map_rejected", r.map_rejected},
                            {"frames_per_camera", r.frames_per_camera}};
        j["reports"] = nlohmann::json::array();
        for (const auto& c : r.reports) j["reports"].push_back(ToJson(c));
        out.push_back(j);
    } else {
        const sim::Scenario base = sim::LoadScenario(FindScenario(o.scenario));
        eval::PatrolConfig pc = PatrolSettings(o);
        pc.use_map = !o.no_map;
        pc.localized = !o.odometry;
        for (int k = 0; k < o.patrols; ++k) {
            const auto r = eval::RunFallPatrol(eval::PatrolVariant(base, k), models, pc,
                                               [](const std::string& s) { std::cout << s << '\r' << std::flush; });
            std::cout << fmt::format(
                "\n{}: {} frames ({:.1f} ms each), {} detections, {} rejected by the map; {} of {} lying people "
                "reported once, {} more than once, {} false positives\n",
                r.scenario, r.frames, r.mean_detect_ms, r.detections, r.map_rejected, r.found_once, r.lying,
                r.found_twice, r.false_positives);
            const auto& t = r.mean_times;
            std::cout << fmt::format("  stages (ms): pre-processing {:.2f} (floor {:.2f}, outliers {:.2f}), supervoxels {:.2f}, patch features {:.2f}, "
                                     "classifier 1 {:.2f}, cluster features {:.2f}, classifier 2 {:.3f}\n",
                                     t.preprocess_ms, t.floor_ms, t.outliers_ms, t.supervoxels_ms, t.patch_features_ms, t.classify_patches_ms,
                                     t.cluster_features_ms, t.classify_clusters_ms);
            for (const auto& c : r.reports) std::cout << "  fallen person at " << ToJson(c).dump() << '\n';
            nlohmann::json j = {{"scenario", r.scenario}, {"frames", r.frames}, {"detections", r.detections},
                                {"map_rejected", r.map_rejected}, {"lying", r.lying}, {"found_once", r.found_once},
                                {"found_twice", r.found_twice}, {"false_positives", r.false_positives}};
            j["reports"] = nlohmann::json::array();
            for (const auto& c : r.reports) j["reports"].push_back(ToJson(c));
            out.push_back(j);
        }
    }
    if (!o.out.empty()) {
        std::ofstream f(o.out);
        PERCEPT_ENSURE(f.good(), "{}: cannot write", o.out);
        f << out.dump(2) << '\n';
    }
    return kOk;
}

void SaveModels(const train::FallModels& m, const fs::path& dir, const std::string& provenance) {
    fs::create_directories(dir);
    for (auto* p : {m.patch.get(), m.cluster.get(), m.baseline.get()}) p->set_provenance(provenance);
    m.patch->Save(dir / kPatchFile);
    m.cluster->Save(dir / kClusterFile);
    m.baseline->Save(dir / kBaselineFile);
}

// The classification stages (supervoxels, classifier 1, clusters, classifier 2) on clouds that
// are already one segmented object each, as a user's own segmentation gives them.
int Classify(const Options& o) {
    const train::FallModels models = LoadModels(o.models);
    fall::FallDetector det(o.detector, models.patch, models.cluster);
    nlohmann::json all = nlohmann::json::array();
    for (const std::string& file : o.clusters) {
        const PointCloud cloud = io::ReadCloud(file);
        std::vector<Eigen::Vector3f> pts;
        pts.reserve(cloud.size());
        for (std::size_t i = 0; i < cloud.size(); ++i) pts.push_back(cloud.Point(i));
        const std::vector<Eigen::Vector3f> body = fall::ClusterToFloorFrame(pts, o.floor_frame);
        fall::FallResult r = det.SegmentPoints(body);
        det.Classify(r);
        std::size_t positive = 0;
        for (const auto& p : r.patches) positive += p.positive;
        float best = -std::numeric_limits<float>::infinity();
        nlohmann::json cands = nlohmann::json::array();
        for (const auto& c : r.candidates) {
            if (c.accepted) best = std::max(best, c.score);
            cands.push_back({{"accepted", c.accepted}, {"score", c.score}, {"x", c.position.x()}, {"y", c.position.y()},
                             {"size", {c.obb.size.x(), c.obb.size.y(), c.obb.size.z()}}});
        }
        const bool fallen = r.Detections() > 0;
        nlohmann::json j = {{"file", file},          {"fallen", fallen},       {"points", body.size()},
                            {"patches", r.patches.size()}, {"positive_patches", positive}, {"candidates", cands}};
        if (fallen) j["best_score"] = best;
        if (o.json) {
            all.push_back(j);
        } else {
            std::cout << fmt::format("{}: {}; {} points, {} patches ({} positive), {} candidate(s), {} accepted{}\n", file,
                                     fallen ? "FALLEN" : "not fallen", body.size(), r.patches.size(), positive,
                                     r.candidates.size(), r.Detections(),
                                     fallen ? fmt::format(" (best score {:.3f})", best) : std::string());
        }
    }
    if (o.json) std::cout << all.dump(2) << "\n";
    return kOk;
}

int Train(const Options& o) {
    const auto fams = Families(o.families);
    const eval::FallProgress progress = TerminalProgress();
    const auto frames = eval::MakeFallFrames(fams, o.first_seed, o.scenes, DataConfig(o), progress);
    train::FallTrainingStats st;
    const auto models = train::TrainFallModels(frames, TrainingConfig(o), &st,
                                               [&](const std::string& s) { progress(s, false); });
    std::string fam;
    for (const auto& f : o.families) fam += (fam.empty() ? "" : ",") + f;
    SaveModels(models, o.out_dir,
               fmt::format("percept fall train --families {} --scenes {} --first-seed {} --views {}{}", fam, o.scenes,
                           o.first_seed, o.views, o.no_grid_search ? " --no-grid-search" : ""));
    std::cout << fmt::format("{} frames; wrote {}, {}, {} in {}\n", st.frames, kPatchFile, kClusterFile, kBaselineFile,
                             o.out_dir);
    return kOk;
}

int Eval(const Options& o) {
    const auto t0 = std::chrono::steady_clock::now();
    std::string md = "# Fallen-person detection: results\n\nGenerated by `percept fall eval";
    if (o.scenes != 60) md += fmt::format(" --scenes {}", o.scenes);
    if (o.test_scenes != 30) md += fmt::format(" --test-scenes {}", o.test_scenes);
    if (o.test_seed != 1001) md += fmt::format(" --test-seed {}", o.test_seed);
    if (o.eval_patrols != 4) md += fmt::format(" --patrols {}", o.eval_patrols);
    if (o.duration_s > 0) md += fmt::format(" --duration {}", o.duration_s);
    const fall::FallDetectorConfig defaults;
    if (o.detector.stride != defaults.stride) md += fmt::format(" --stride {}", o.detector.stride);
    if (o.detector.max_cluster_length_m != defaults.max_cluster_length_m)
        md += fmt::format(" --max-cluster-length {}", o.detector.max_cluster_length_m);
    if (!o.detector.weighted_position) md += " --box-centre";
    if (o.skip_patrols) md += " --skip-patrols";
    if (o.no_grid_search) md += " --no-grid-search";
    md += fmt::format(" --out {}`", o.out);
    md += " (deterministic). Scenes are generated lying-pose rooms (docs/fall.md): `open` (large rooms, little "
          "clutter; the seed's Lab A) and `cluttered` (small furnished rooms, bags, pets, clothes, glass; Lab B), "
          "five robot-like Kinect v2 views each. A detection within 1 m of a lying person's centre is a hit "
          "(Sec. 6.3).\n\n";
    const train::SceneFamily open = train::SceneFamily::kOpen, clut = train::SceneFamily::kCluttered;
    const eval::FallProgress progress = TerminalProgress();
    std::vector<eval::FallStageScores> split_scores;
    for (int split = 0; split < 2; ++split) {
        eval::FallSplitConfig c;
        c.train_family = split == 0 ? open : clut;
        c.test_family = split == 0 ? clut : open;
        c.first_seed = o.first_seed;
        c.test_seed = o.test_seed;
        c.scenes = o.scenes;
        c.test_scenes = o.test_scenes;
        c.data = DataConfig(o);
        c.training = TrainingConfig(o);
        progress(fmt::format("split {}: train on {}, test on {}", split + 1, train::ToString(c.train_family),
                             train::ToString(c.test_family)), false);
        const eval::FallSplitResult r = eval::RunFallSplit(c, progress);
        md += eval::FallSplitMarkdown(split + 1, c, r);
        std::cout << eval::FallStageTable(r.scores);
        split_scores.push_back(r.scores);
    }
    md += eval::FallMeanMarkdown(split_scores);
    if (!o.skip_patrols) {
        const train::FallModels shipped = LoadModels(o.models);
        md += fmt::format("## Patrols of `{}` with the shipped models (single view + map + multi-view)\n\n", o.scenario);
        md += "Every second frame of the robot's camera (7.5 Hz); map verification on the scene's map through the "
              "robot's localized pose (exact in the simulator; `--odometry` uses its 1 % drift instead); "
              "validation every 10 s of simulated time. Patrol k uses seed + k and "
              "starts at waypoint 3k.\n\n" + eval::PatrolTableHeader();
        const sim::Scenario base = sim::LoadScenario(FindScenario(o.scenario));
        const eval::PatrolConfig pc = PatrolSettings(o);
        std::size_t fps = 0;
        for (int k = 0; k < o.eval_patrols; ++k) {
            const auto r = eval::RunFallPatrol(eval::PatrolVariant(base, k), shipped, pc,
                                               [](const std::string& s) { std::cout << s << '\r' << std::flush; });
            std::cout << '\n';
            fps += r.false_positives;
            md += eval::PatrolRowMarkdown(k + 1, r);
        }
        md += fmt::format("\nFalse positives over {} patrols: {}.\n", o.eval_patrols, fps);
    }
    md += fmt::format("\nRun time: {:.0f} s.\n",
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::ofstream f(o.out);
    PERCEPT_ENSURE(f.good(), "{}: cannot write", o.out);
    f << md;
    std::cout << "wrote " << o.out << '\n';
    return kOk;
}

void AddDetectorOptions(CLI::App* cmd, fall::FallDetectorConfig& d) {
    cmd->add_option("--stride", d.stride, "decimation of the depth image before the outlier removal")
        ->capture_default_str()
        ->check(CLI::Range(1, 8));
    cmd->add_option("--max-cluster-length", d.max_cluster_length_m,
                    "clusters longer than this (m) are linked again at half the tolerance (0: never)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 100.0));
    cmd->add_flag_callback(
        "--box-centre", [&d] { d.weighted_position = false; },
        "place each candidate at its box centre (the seed's) instead of the mean of its patches weighted by their "
        "squared classifier-1 scores");
}

}  // namespace

void AddFallCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "fall",
        "Detect people lying on the floor from a patrolling robot: the single-view detector (floor removal, "
        "supervoxels, two SVMs), map verification and multi-view validation, on a simulated patrol (default: "
        "home-patrol) or a recording. Prints every confirmed fallen person once.");
    cmd->require_subcommand(0, 1);
    cmd->add_option("--scenario", o->scenario, "robot scenario to simulate")->capture_default_str();
    cmd->add_option("--recording", o->recording, "run on a recording instead (world-frame cameras, its map)");
    cmd->add_option("--patrols", o->patrols, "simulated patrols (variants of the scenario)")->capture_default_str();
    cmd->add_option("--duration", o->duration_s, "seconds per patrol (0: the scenario's)")->capture_default_str()->check(Seconds());
    cmd->add_option("--frame-step", o->frame_step, "process every n-th frame")->capture_default_str()->check(CLI::Range(1, 100));
    cmd->add_option("--models", o->models, "folder with the three model files (default: the shipped ones)");
    cmd->add_flag("--no-map", o->no_map, "skip map verification");
    cmd->add_flag("--odometry", o->odometry,
                  "project detections with the robot's drifting odometry instead of its localized pose");
    cmd->add_option("--out", o->out, "JSON report to write");
    AddDetectorOptions(cmd, o->detector);
    cmd->callback([&run, o, cmd] {
        if (cmd->get_subcommands().empty()) run = [o] { return Patrol(*o); };
    });

    CLI::App* cls = cmd->add_subcommand(
        "classify",
        "The detector's classification stages (supervoxels, classifier 1, clusters, classifier 2) on clouds that are "
        "already segmented, one object each: prints per file whether it is a fallen person, with the scores. The "
        "clouds are in a camera optical frame (y down, the camera roughly level), or in a floor frame (z up) with "
        "--floor-frame; the floor is put under the lowest points.");
    cls->add_option("clusters", o->clusters, "PCD or PLY files, one object each")->required()->check(CLI::ExistingFile);
    cls->add_flag("--floor-frame", o->floor_frame, "the clouds are in a floor frame (z up), not a camera's");
    cls->add_flag("--json", o->json, "print the results as JSON");
    cls->add_option("--models", o->models, "folder with the model files (default: the shipped ones)");
    AddDetectorOptions(cls, o->detector);
    cls->callback([&run, o] { run = [o] { return Classify(*o); }; });

    CLI::App* train = cmd->add_subcommand(
        "train",
        "Train classifier 1 (patches), classifier 2 (clusters) and baseline B's forest on generated lying-pose "
        "scenes, with grid search and 10-fold cross-validation; writes the three model files percept ships.");
    train->add_option("--families", o->families, "scene families (open, cluttered, negatives)")->capture_default_str();
    train->add_option("--scenes", o->scenes, "scenes per family")->capture_default_str();
    train->add_option("--first-seed", o->first_seed, "seed of the first scene")->capture_default_str();
    train->add_option("--views", o->views, "robot viewpoints per scene")->capture_default_str();
    train->add_flag("--no-grid-search", o->no_grid_search, "use the seed's C and gamma");
    AddDetectorOptions(train, o->detector);
    train->add_option("--out-dir", o->out_dir, "folder for the model files")->required();
    train->callback([&run, o] { run = [o] { return Train(*o); }; });

    CLI::App* ev = cmd->add_subcommand(
        "eval",
        "Per-stage accuracy / precision / recall / F0.5 on held-out generated scenes (two splits: train on one "
        "family, test on the other) against baseline B, then whole patrols with the shipped models; writes a "
        "Markdown report.");
    ev->add_option("--scenes", o->scenes, "training scenes per split")->capture_default_str();
    ev->add_option("--test-scenes", o->test_scenes, "test scenes per split")->capture_default_str();
    ev->add_option("--test-seed", o->test_seed,
                   "seed of the first test scene (training uses 1..--scenes; 2001: the validation scenes, where the "
                   "weighted detection position was chosen)")
        ->capture_default_str()
        ->check(Positive());
    ev->add_option("--patrols", o->eval_patrols, "patrols of --scenario")->capture_default_str();
    ev->add_option("--scenario", o->scenario, "robot scenario")->capture_default_str();
    ev->add_option("--duration", o->duration_s, "seconds per patrol (0: the scenario's)")->capture_default_str()->check(Seconds());
    ev->add_option("--models", o->models, "folder with the shipped models");
    ev->add_flag("--no-grid-search", o->no_grid_search, "use the seed's C and gamma");
    ev->add_flag("--skip-patrols", o->skip_patrols, "only the per-stage tables");
    AddDetectorOptions(ev, o->detector);
    ev->add_option("--out", o->out, "Markdown file to write")->required();
    ev->callback([&run, o] { run = [o] { return Eval(*o); }; });
}

}  // namespace percept::apps
