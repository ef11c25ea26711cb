#include "Job.hpp"

#include "Commands.hpp"
#include "JsonStats.hpp"

#include "percept/core/Error.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/eval/Metrics.hpp"
#include "percept/io/TrackStream.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/pipeline/Pictures.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <thread>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_job_stop{false};
void OnJobStop(int) { g_job_stop = true; }

// One camera's frame at a snapshot moment, and the fused tracks when the master processed it.
struct Shot {
    bool taken = false, processed = false;
    std::int64_t index = -1;
    Stamp stamp_ns = 0;
    std::shared_ptr<const CameraInfo> camera;
    ColorImage image;  // color, else IR rescaled, else depth as gray
    Isometry3d T_world_cam = Isometry3d::Identity();
    std::vector<Track> tracks;
};

// The shot's tile: its image with the fused skeletons, and what it shows.
ColorImage ShotTile(const Shot& s, const std::string& camera_id, Stamp t0) {
    const std::string label = s.taken ? fmt::format("{}  t={:.2f} s  {} track(s){}", camera_id, ToSeconds(s.stamp_ns - t0),
                                                    s.tracks.size(), s.processed ? "" : " (not processed)")
                                      : camera_id + ": no frame";
    return pipeline::SnapshotTile(s.image, s.camera.get(), s.T_world_cam, s.tracks, label);
}

}  // namespace

int RunJob(pipeline::FrameSource& source, const pipeline::PipelineConfig& config, const JobOptions& options,
           const WorldTruth& world_truth) {
    const NetworkInfo& network = source.network();
    PERCEPT_ENSURE(options.reference_camera < network.cameras.size(), "reference camera {} of {} cameras",
                   options.reference_camera, network.cameras.size());
    std::error_code ec;
    fs::create_directories(options.out_dir, ec);
    if (ec) PERCEPT_THROW("cannot create the output folder {}: {}", options.out_dir.string(), ec.message());
    io::TrackStreamWriter tracks_file(options.out_dir / "tracks.jsonl");
    // The cameras beside the tracks: `percept view --tracks` draws them.
    io::WriteNetworkYaml(options.out_dir / "network.yaml", network);

    const std::string ref_id = network.cameras[options.reference_camera].id;
    eval::TruthLog truth_log(ref_id, eval::EvalConfig{}.min_visible_joints, 10.0);
    eval::PoseEvaluator evaluator;
    bool scored = false;

    // Snapshot moments: spread over the run's estimated length (frames / sum of camera rates).
    double rate_sum = 0;
    for (const auto& c : network.cameras) rate_sum += c.rate_hz;
    const double length_s = rate_sum > 0 ? static_cast<double>(source.FrameCount()) / rate_sum : 0;
    // The viewer: the run at the recorded speed, with the page's play, pause, speed and seek.
    std::unique_ptr<LivePlayback> playback;
    std::unique_ptr<LiveView> live;
    std::optional<CameraRows> camera_rows;
    if (options.view.on) {
        playback = std::make_unique<LivePlayback>();
        live = std::make_unique<LiveView>(options.view, network, options.name, options.quiet,
                                          [p = playback.get()](const std::string& cmd, double v) { p->Command(cmd, v); }, length_s);
        camera_rows.emplace(network);
    }
    const int n_shots = std::max(0, options.snapshots);
    std::vector<std::vector<Shot>> shots(static_cast<std::size_t>(n_shots), std::vector<Shot>(network.cameras.size()));
    std::mutex shot_mutex;
    std::map<std::string, std::size_t> camera_index;
    for (std::size_t i = 0; i < network.cameras.size(); ++i) camera_index[network.cameras[i].id] = i;

    pipeline::RunHooks hooks;
    // With the viewer, each frame waits for its stamp's time since the first, on the playback's clock.
    std::optional<Stamp> paced_first;
    std::mutex pace_mutex;
    hooks.on_frame = [&](const pipeline::SourceFrame& f) {
        if (playback) {
            Stamp first;
            {
                std::lock_guard lock(pace_mutex);
                if (!paced_first) paced_first = f.frame.stamp_ns;
                first = *paced_first;
            }
            playback->WaitFor(ToSeconds(std::max<Stamp>(0, f.frame.stamp_ns - first)));
        }
        if (f.truth) truth_log.Add(f.frame.camera_id, *f.truth);
        const auto ci = camera_index.find(f.frame.camera_id);
        if (ci == camera_index.end()) return;
        const double rate = network.cameras[ci->second].rate_hz;
        for (int k = 0; k < n_shots; ++k) {
            const auto target = static_cast<std::int64_t>((k + 0.5) / n_shots * length_s * rate);
            std::lock_guard lock(shot_mutex);
            Shot& s = shots[static_cast<std::size_t>(k)][ci->second];
            if (s.taken || f.frame.index < target) continue;
            s.taken = true;
            s.index = f.frame.index;
            s.stamp_ns = f.frame.stamp_ns;
            s.camera = f.frame.camera;
            s.image = pipeline::Viewable(f.frame);
        }
    };
    std::size_t last_percent = 0;
    if (!options.quiet)
        hooks.progress = [&](std::size_t done, std::size_t total) {
            const std::size_t p = total ? done * 100 / total : 100;
            if (p / 10 == last_percent / 10 && p != 100) return;
            if (p == 100 && last_percent == 100) return;
            last_percent = p;
            std::cerr << fmt::format("run: {:3d}% ({} of {} frames)\n", p, done, total);
        };

    std::map<std::int64_t, std::vector<Eigen::Vector2d>> paths, true_paths;
    Stamp last_written = 0, first_stamp = 0;
    bool any = false;
    const Stamp write_period = options.track_rate_hz > 0 ? static_cast<Stamp>(1e9 / options.track_rate_hz) : 0;
    std::size_t lines = 0;
    const pipeline::Master* master_ptr = nullptr;
    track::TrackOutputOptions track_options;
    track_options.joints = config.joint_output;
    NodeOutput last_out;  // the newest output processed (its stamp and camera), for the final line
    auto on_processed = [&](const NodeOutput& out, const track::SkeletonTracker& tracker) {
        if (!any) first_stamp = out.stamp_ns, any = true;
        last_out.camera_id = out.camera_id;
        last_out.stamp_ns = out.stamp_ns;
        std::vector<Track> tracks;
        bool have = false;
        auto get = [&]() -> const std::vector<Track>& {
            // The master's tracks carry the stable ids and names of face re-identification.
            if (!have) tracks = master_ptr ? master_ptr->Tracks(track_options) : tracker.Tracks(track_options), have = true;
            return tracks;
        };
        if (camera_rows) camera_rows->Count(out.camera_id);
        if (lines == 0 || out.stamp_ns - last_written >= write_period) {
            last_written = out.stamp_ns;
            const auto people = master_ptr ? master_ptr->PeopleTracks(out.stamp_ns) : std::vector<Track>{};
            tracks_file.Write(out.stamp_ns, out.camera_id, get(), people);
            if (live) live->Publish(out.stamp_ns, get(), people, camera_rows->Rows(), playback->playing());
            ++lines;
            for (const Track& t : get()) paths[t.id].push_back(t.position.head<2>());
            if (world_truth)
                if (const auto w = world_truth(out.stamp_ns))
                    for (const auto& p : w->people) true_paths[p.id].push_back(p.position.head<2>());
        }
        if (const auto rt = eval::TruthForOutput(truth_log, out, world_truth)) {
            evaluator.Add(get(), rt->Instant(network.Find(ref_id), out.T_world_cam));
            scored = true;
        }
        const auto ci = camera_index.find(out.camera_id);
        if (ci == camera_index.end()) return;
        std::lock_guard lock(shot_mutex);
        for (auto& moment : shots) {
            Shot& s = moment[ci->second];
            if (s.taken && !s.processed && s.index == out.frame_index) {
                s.processed = true;
                s.T_world_cam = out.T_world_cam;
                s.tracks = get();
            }
        }
    };

    pipeline::Master master(network, config, on_processed);
    master_ptr = &master;
    const pipeline::RunStats run = pipeline::RunPipeline(source, config, master, hooks);
    // The last state, when the rate limit skipped it: a short run still ends with its tracks.
    if (any && last_out.stamp_ns > last_written) {
        tracks_file.Write(last_out.stamp_ns, last_out.camera_id, master.Tracks(track_options),
                          master.PeopleTracks(last_out.stamp_ns));
        ++lines;
    }
    tracks_file.Close();

    nlohmann::json m = {{"name", options.name},
                        {"estimator", config.estimator},
                        {"deterministic", config.deterministic},
                        {"frames", run.frames},
                        {"failed_frames", run.failed_frames},
                        {"skipped_frames", run.skipped_frames},
                        {"seconds", run.seconds},
                        {"frames_per_second", run.seconds > 0 ? static_cast<double>(run.frames) / run.seconds : 0.0},
                        {"tracks_lines", lines},
                        {"tracks_seen", paths.size()},
                        {"master", ToJson(run.master)},
                        {"tracker", ToJson(master.tracker().stats())},
                        {"people_tracker", ToJson(master.people_tracker().stats())}};
    if (const auto* f = master.face_reid()) m["faces"] = ToJson(*f);
    for (std::size_t i = 0; i < run.nodes.size(); ++i) {
        nlohmann::json n = ToJson(run.nodes[i]);
        n["camera"] = network.cameras[i].id;
        m["nodes"].push_back(n);
    }
    if (scored)
        m["accuracy"] = {{"reference_camera", ref_id},
                         {"mpjpe_m", ToJson(evaluator.mpjpe_m())},
                         {"reprojection_px", ToJson(evaluator.reprojection_px())},
                         {"mot", ToJson(evaluator.mot())}};
    {
        std::ofstream f(options.out_dir / "metrics.json");
        f << m.dump(2) << '\n';
        if (!f) PERCEPT_THROW("cannot write {}", (options.out_dir / "metrics.json").string());
    }
    io::WriteColor(options.out_dir / "top_view.png", pipeline::TopView(network, paths, true_paths));
    if (n_shots > 0) {
        std::vector<std::vector<ColorImage>> rows;
        for (auto& moment : shots) {
            std::vector<ColorImage> tiles;
            for (std::size_t c = 0; c < moment.size(); ++c) tiles.push_back(ShotTile(moment[c], network.cameras[c].id, first_stamp));
            rows.push_back(std::move(tiles));
        }
        io::WriteColor(options.out_dir / "snapshots.png", pipeline::Mosaic(rows));
    }

    std::cout << fmt::format("{}: {} frames in {:.1f} s ({:.1f} frames/s), {} track(s) seen, {} failed frame(s){}\n",
                             options.name, run.frames, run.seconds, m["frames_per_second"].get<double>(), paths.size(),
                             run.failed_frames,
                             run.skipped_frames ? fmt::format(", {} unreadable frame(s) skipped", run.skipped_frames)
                                                : std::string());
    if (scored) {
        const auto& mot = evaluator.mot();
        std::cout << fmt::format("accuracy on {}: MPJPE {:.1f} mm, reprojection {:.2f} px, MOTA {:.3f}, MOTP {:.1f} mm, "
                                 "{} ID switch(es)\n",
                                 ref_id, 1000 * evaluator.mpjpe_m().all.mean, evaluator.reprojection_px().all.mean,
                                 mot.Mota(), 1000 * mot.MotpM(), mot.id_switches);
    }
    if (config.people_detection)
        std::cout << fmt::format("people tracker: {} detections, {} track(s) confirmed\n",
                                 master.people_tracker().stats().detections, master.people_tracker().stats().confirmed);
    std::cout << "wrote " << (options.out_dir / "tracks.jsonl").string() << ", network.yaml, metrics.json, top_view.png"
              << (n_shots > 0 ? ", snapshots.png" : "") << "\n";
    if (live) {
        std::cout << std::flush;
        std::signal(SIGINT, OnJobStop);
        std::signal(SIGTERM, OnJobStop);
        live->Hold(g_job_stop);
    }
    return kOk;
}

}  // namespace percept::apps
