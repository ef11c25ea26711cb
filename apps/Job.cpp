#include "Job.hpp"

#include "Commands.hpp"
#include "JsonStats.hpp"

#include "percept/core/Error.hpp"
#include "percept/eval/Metrics.hpp"
#include "percept/io/Preview.hpp"
#include "percept/io/TrackStream.hpp"
#include "percept/pose/Draw.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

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

// What a person can look at: color, else IR contrast-stretched, else depth in false color.
ColorImage Viewable(const Frame& f) {
    if (!f.color.empty()) return f.color;
    if (!f.ir.empty()) return io::StretchIr(f.ir);
    if (!f.depth.empty()) return io::FalseColorDepth(f.depth, f.camera ? f.camera->depth_unit_m : 0.001, 0.5, 8.0);
    return {};
}

// The fused skeletons drawn into the shot's image (world -> camera -> the image's imager).
cv::Mat DrawShot(Shot& s, const std::string& camera_id, Stamp t0) {
    const bool color = s.camera && s.camera->color && s.image.width() == s.camera->color->width();
    const Intrinsics* K = !s.camera ? nullptr : color ? &*s.camera->color : s.camera->depth ? &*s.camera->depth : nullptr;
    std::vector<Skeleton2D> people;
    if (K) {
        const Isometry3d T_img_world = (color ? s.camera->T_cam_color.inverse() : Isometry3d::Identity()) * s.T_world_cam.inverse();
        for (const Track& t : s.tracks) {
            if (!t.skeleton) continue;
            Skeleton2D p;
            p.id = t.id;
            p.score = t.confidence;
            for (int j = 0; j < kNumJoints; ++j) {
                const Joint3D& q = t.skeleton->joints[j];
                if (!q.valid) continue;
                const Eigen::Vector3d pc = T_img_world * q.position;
                if (pc.z() < 0.1) continue;
                p.joints[j].pixel = K->Project(pc);
                p.joints[j].valid = K->Contains(p.joints[j].pixel);
                p.joints[j].score = 1.0f;
            }
            people.push_back(p);
        }
    }
    if (!s.image.empty()) pose::DrawSkeletons(s.image, people);
    cv::Mat rgb = s.image.empty() ? cv::Mat(240, 320, CV_8UC3, cv::Scalar(40, 40, 40))
                                  : cv::Mat(s.image.height(), s.image.width(), CV_8UC3, s.image.data()).clone();
    cv::Mat small;
    cv::resize(rgb, small, cv::Size(400, std::max(1, rgb.rows * 400 / std::max(1, rgb.cols))), 0, 0, cv::INTER_AREA);
    const std::string label = s.taken ? fmt::format("{}  t={:.2f} s  {} track(s){}", camera_id, ToSeconds(s.stamp_ns - t0),
                                                    s.tracks.size(), s.processed ? "" : " (not processed)")
                                      : camera_id + ": no frame";
    cv::putText(small, label, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
    return small;
}

void WriteRgb(const fs::path& file, const cv::Mat& rgb) {
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    if (!cv::imwrite(file.string(), bgr)) PERCEPT_THROW("cannot write {}", file.string());
}

// Trajectories seen from above: the cameras, each track's path, the true paths in grey.
void WriteTopView(const fs::path& file, const NetworkInfo& network, const std::map<std::int64_t, std::vector<Eigen::Vector2d>>& tracks,
                  const std::map<std::int64_t, std::vector<Eigen::Vector2d>>& truth) {
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    auto extend = [&](const Eigen::Vector2d& p) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    };
    for (const auto& c : network.cameras)
        if (c.mount == Mount::kFixed) extend(c.T_world_cam.translation().head<2>());
    for (const auto* m : {&tracks, &truth})
        for (const auto& [id, pts] : *m)
            for (const auto& p : pts) extend(p);
    if (lo.x() > hi.x()) lo = hi = Eigen::Vector2d::Zero();
    lo -= Eigen::Vector2d(0.5, 0.5);
    hi += Eigen::Vector2d(0.5, 0.5);
    const double scale = 800.0 / std::max(1.0, std::max(hi.x() - lo.x(), hi.y() - lo.y()));
    const int w = static_cast<int>((hi.x() - lo.x()) * scale), h = static_cast<int>((hi.y() - lo.y()) * scale);
    cv::Mat img(h + 30, w, CV_8UC3, cv::Scalar(255, 255, 255));
    auto px = [&](const Eigen::Vector2d& p) {
        return cv::Point(static_cast<int>((p.x() - lo.x()) * scale), static_cast<int>((hi.y() - p.y()) * scale));
    };
    // A 1 m grid, coarser by powers of ten over large extents (at most ~100 lines a side; a
    // camera placed kilometres away made the 1 m loop run for ever).
    const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    const double grid = std::pow(10.0, std::max(0.0, std::ceil(std::log10(std::max(1.0, extent) / 100.0))));
    for (double x = std::ceil(lo.x() / grid) * grid; x <= hi.x(); x += grid)
        cv::line(img, px({x, lo.y()}), px({x, hi.y()}), {230, 230, 230});
    for (double y = std::ceil(lo.y() / grid) * grid; y <= hi.y(); y += grid)
        cv::line(img, px({lo.x(), y}), px({hi.x(), y}), {230, 230, 230});
    for (const auto& [id, pts] : truth)
        for (std::size_t i = 1; i < pts.size(); ++i) cv::line(img, px(pts[i - 1]), px(pts[i]), {170, 170, 170}, 5, cv::LINE_AA);
    for (const auto& [id, pts] : tracks) {
        const auto rgb = pose::PersonColor(static_cast<std::size_t>(id));  // as in the snapshots
        const cv::Scalar color(rgb[0], rgb[1], rgb[2]);
        for (std::size_t i = 1; i < pts.size(); ++i) cv::line(img, px(pts[i - 1]), px(pts[i]), color, 2, cv::LINE_AA);
        if (!pts.empty())
            cv::putText(img, fmt::format("#{}", id), px(pts.front()) + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                        color, 1, cv::LINE_AA);
    }
    for (const auto& c : network.cameras) {
        if (c.mount != Mount::kFixed) continue;
        const cv::Point p = px(c.T_world_cam.translation().head<2>());
        const Eigen::Vector3d z = c.T_world_cam.linear().col(2);
        const Eigen::Vector2d dir = z.head<2>().norm() > 1e-6 ? Eigen::Vector2d(z.head<2>().normalized()) : Eigen::Vector2d(1, 0);
        cv::arrowedLine(img, p, px(c.T_world_cam.translation().head<2>() + 0.6 * dir), {0, 0, 0}, 2, cv::LINE_AA);
        cv::putText(img, c.id, p + cv::Point(6, 14), cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    }
    cv::putText(img, fmt::format("tracks (colour, #id at the start), ground truth (grey), grid {:g} m", grid), {8, h + 20},
                cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
    WriteRgb(file, img);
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

    const std::string ref_id = network.cameras[options.reference_camera].id;
    eval::TruthLog truth_log(ref_id, eval::EvalConfig{}.min_visible_joints, 10.0);
    eval::PoseEvaluator evaluator;
    bool scored = false;

    // Snapshot moments: spread over the run's estimated length (frames / sum of camera rates).
    double rate_sum = 0;
    for (const auto& c : network.cameras) rate_sum += c.rate_hz;
    const double length_s = rate_sum > 0 ? static_cast<double>(source.FrameCount()) / rate_sum : 0;
    const int n_shots = std::max(0, options.snapshots);
    std::vector<std::vector<Shot>> shots(static_cast<std::size_t>(n_shots), std::vector<Shot>(network.cameras.size()));
    std::mutex shot_mutex;
    std::map<std::string, std::size_t> camera_index;
    for (std::size_t i = 0; i < network.cameras.size(); ++i) camera_index[network.cameras[i].id] = i;

    pipeline::RunHooks hooks;
    hooks.on_frame = [&](const pipeline::SourceFrame& f) {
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
            s.image = Viewable(f.frame);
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
            if (!have) tracks = tracker.Tracks(track_options), have = true;
            return tracks;
        };
        if (lines == 0 || out.stamp_ns - last_written >= write_period) {
            last_written = out.stamp_ns;
            tracks_file.Write(out.stamp_ns, out.camera_id, get(),
                              master_ptr ? master_ptr->PeopleTracks(out.stamp_ns) : std::vector<Track>{});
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
    WriteTopView(options.out_dir / "top_view.png", network, paths, true_paths);
    if (n_shots > 0) {
        std::vector<cv::Mat> rows;
        for (auto& moment : shots) {
            std::vector<cv::Mat> tiles;
            for (std::size_t c = 0; c < moment.size(); ++c) tiles.push_back(DrawShot(moment[c], network.cameras[c].id, first_stamp));
            int hmax = 0;
            for (const auto& t : tiles) hmax = std::max(hmax, t.rows);
            for (auto& t : tiles)
                if (t.rows < hmax) cv::copyMakeBorder(t, t, 0, hmax - t.rows, 0, 0, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
            cv::Mat row;
            cv::hconcat(tiles, row);
            rows.push_back(row);
        }
        cv::Mat all;
        cv::vconcat(rows, all);
        WriteRgb(options.out_dir / "snapshots.png", all);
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
    std::cout << "wrote " << (options.out_dir / "tracks.jsonl").string() << ", metrics.json, top_view.png"
              << (n_shots > 0 ? ", snapshots.png" : "") << "\n";
    return kOk;
}

}  // namespace percept::apps
