// percept eval --skeleton-depth and percept skeleton: the depth-only multi-view skeleton (seed
// thesis chapter 3) scored on simulated scenarios, and drawn on a recording's frames.
#include "Commands.hpp"
#include "Paths.hpp"

#include "CameraFrames.hpp"

#include "percept/core/Error.hpp"
#include "percept/detect/FrameDetector.hpp"
#include "percept/detect/GroundPlane.hpp"
#include "percept/eval/DepthSkeletonExperiment.hpp"
#include "percept/fusion/BodyPartForest.hpp"
#include "percept/fusion/Draw.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/PointCloudIo.hpp"
#include "percept/io/Recording.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/pipeline/CameraNode.hpp"
#include "percept/pose/Lifting.hpp"
#include "percept/pose/MoveNet.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iostream>

namespace percept::apps {

/// The forest file given, else the shipped one (models/percept/body_parts_forest.bpf).
std::shared_ptr<const fusion::BodyPartForest> LoadBodyPartForest(const std::string& file);

namespace {

namespace fs = std::filesystem;

struct SkeletonOptions {
    std::string recording, camera, depth, pcd, intrinsics, forest, out;
    long long frame = -1;
    double depth_unit_m = 0.001, camera_height_m = 0;
    bool no_fuse = false, compare_rgb = false, no_classifier = false;
    int stride = 1;
};

// --compare-rgb: each depth skeleton against the RGB skeleton (MoveNet + lifting) nearest it on
// the same frame, per joint, as a pseudo ground truth where no truth exists.
struct RgbComparison {
    std::vector<Skeleton3D> rgb;  // world frame
    std::array<double, kNumJoints> sum{};
    std::array<int, kNumJoints> n{};
    void Compare(const Skeleton3D& depth, const std::string& what) {
        const auto m = depth.MeanPosition();
        const Skeleton3D* best = nullptr;
        double bd = 0.5;
        for (const auto& r : rgb)
            if (const auto rm = r.MeanPosition(); m && rm && (*rm - *m).norm() < bd) bd = (*rm - *m).norm(), best = &r;
        if (!best) {
            std::cout << "  " << what << ": no RGB skeleton within 0.5 m\n";
            return;
        }
        std::string line;
        for (int j = 0; j < kNumJoints; ++j) {
            const auto& a = depth.joints[static_cast<std::size_t>(j)];
            const auto& b = best->joints[static_cast<std::size_t>(j)];
            if (!a.valid || !b.valid) continue;
            const double d = (a.position - b.position).norm();
            sum[static_cast<std::size_t>(j)] += d, ++n[static_cast<std::size_t>(j)];
            line += fmt::format(" {} {:.0f}", JointName(static_cast<Joint>(j)), 1000 * d);
        }
        std::cout << "  " << what << " vs RGB (mm):" << line << "\n";
    }
};

void Report(const fusion::DepthSkeletonResult& r, const std::string& what, const fs::path& png) {
    std::cout << fmt::format("{}: {}, {} camera(s), {} joints, ICP {} accepted / {} refused, facing {} ({}){}\n", what,
                             fusion::ToString(r.status), r.cameras, r.skeleton.CountValid(), r.icp_accepted, r.icp_refused,
                             fusion::ToString(r.frontal.cue), r.single_view ? "single view" : "fused",
                             r.flipped ? ", seen from behind (labelled mirrored)" : "");
    for (int j = 0; j < kNumJoints; ++j) {
        const Joint3D& jt = r.skeleton.joints[static_cast<std::size_t>(j)];
        if (jt.valid)
            std::cout << fmt::format("  {:<15} {:+.3f} {:+.3f} {:+.3f}  sigma {:.3f} m\n", JointName(static_cast<Joint>(j)),
                                     jt.position.x(), jt.position.y(), jt.position.z(), std::sqrt(jt.covariance.trace() / 3));
    }
    io::WriteColor(png, fusion::DrawDepthSkeleton(r));
    std::cout << "wrote " << png.string() << '\n';
}

int RunSkeleton(const SkeletonOptions& o) {
    const auto forest = LoadBodyPartForest(o.forest);
    fusion::DepthSkeletonConfig sc;
    sc.stride = o.stride;
    const fusion::DepthSkeletonEstimator est(forest, sc);
    fs::create_directories(o.out);
    detect::PeopleDetectorConfig dc;
    dc.person_mask = true;
    dc.ground.camera_height_prior_m = o.camera_height_m;
    if (!o.pcd.empty()) {  // an already segmented person cloud
        const PointCloud pc = io::ReadCloud(o.pcd);
        const Intrinsics K = io::ReadIntrinsics(o.intrinsics);
        fusion::PersonView v{"cloud", Isometry3d::Identity(), K, {}};
        for (std::size_t i = 0; i < pc.size(); ++i)
            if (pc.IsValid(i)) v.points_cam.push_back(pc.Point(i));
        Report(est.EstimateSingle(v, {}), o.pcd, fs::path(o.out) / (fs::path(o.pcd).stem().string() + ".png"));
        return kOk;
    }
    if (!o.depth.empty()) {  // one depth image: the floor by RANSAC
        Frame f;
        f.camera_id = "file";
        f.depth = io::ReadImage16(o.depth);
        const Intrinsics K = io::ReadIntrinsics(o.intrinsics, {f.depth.width(), f.depth.height()});
        detect::FrameDetector det(K, o.depth_unit_m, dc, nullptr, detect::ImageKind::kNone);
        const auto r = det.Detect(f, std::nullopt);
        std::cout << fmt::format("{}: {}, {} people\n", o.depth, detect::ToString(r.status), r.people.size());
        auto points = fusion::MaskedPoints(det.cloud(), r.mask, r.people.size());
        for (std::size_t p = 0; p < r.people.size(); ++p) {
            fusion::PersonView v{"file", Isometry3d::Identity(), K, std::move(points[p])};
            // Without a calibration the camera frame is the world: the floor plane gives "up".
            if (r.plane) {
                Isometry3d T = Isometry3d::Identity();  // world z = the plane normal, origin on the floor
                const Eigen::Vector3d n = r.plane->normal;
                Eigen::Vector3d x = Eigen::Vector3d::UnitX() - n * n.x();
                x.normalize();
                T.linear().row(0) = x.transpose();
                T.linear().row(1) = n.cross(x).transpose();
                T.linear().row(2) = n.transpose();
                T.translation() = Eigen::Vector3d(0, 0, r.plane->d);
                v.T_world_cam = T;
            }
            Report(est.EstimateSingle(v, {}), fmt::format("{} person {}", o.depth, p),
                   fs::path(o.out) / fmt::format("{}-person{}.png", fs::path(o.depth).stem().string(), p));
        }
        return kOk;
    }
    // A recording: one frame of every camera (or of --camera), each person single-view, and
    // fused over the cameras that see them.
    io::RecordingReader reader(o.recording);
    std::vector<std::string> cameras;
    for (const auto& c : reader.network().cameras)
        if (c.has_depth && c.depth && (o.camera.empty() || c.id == o.camera)) cameras.push_back(c.id);
    if (cameras.empty()) PERCEPT_THROW("{}: no depth camera{}", o.recording, o.camera.empty() ? "" : " '" + o.camera + "'");
    struct Person {
        Eigen::Vector2d xy;
        std::vector<fusion::PersonView> views;
    };
    std::vector<Person> people;
    std::unique_ptr<pose::MoveNetEstimator> movenet;
    if (o.compare_rgb) movenet = std::make_unique<pose::MoveNetEstimator>();
    RgbComparison cmp;
    for (const auto& id : cameras) {
        reader.Rewind();
        const CameraInfo& cam = *reader.network().Find(id);
        // The detector a camera node runs: its person classifier on the camera's color or IR
        // image rejects walls and furniture of a person's size (--no-classifier: every cluster).
        pipeline::PipelineConfig pc;
        pc.detector = dc;
        detect::FrameDetector det = o.no_classifier
                                        ? detect::FrameDetector(*cam.depth, cam.depth_unit_m, dc, nullptr, detect::ImageKind::kNone)
                                        : pipeline::MakeFrameDetector(cam, pc);
        std::cout << id << ": person classifier " << (det.classifier() ? det.classifier()->Describe() : std::string("none"))
                  << "\n";
        ForCameraFrames(reader, id, o.frame, false, [&](const Frame& f) {
            if (movenet) {  // the RGB skeletons of this frame, lifted with its depth
                if (f.color.empty() || !cam.color || !pipeline::RegisteredToDepth(*cam.color, *cam.depth, cam.T_cam_color)) {
                    std::cout << id << ": no color registered to the depth: no RGB comparison\n";
                } else {
                    const double sx = double(cam.depth->width()) / f.color.width(), sy = double(cam.depth->height()) / f.color.height();
                    for (const auto& s2 : movenet->Estimate(f.color)) {
                        Skeleton3D c = pose::LiftSkeleton(pose::ScalePixels(s2, sx, sy), f.depth.View(), *cam.depth);
                        if (c.CountValid() >= 4) cmp.rgb.push_back(c.Transformed(f.T_world_cam));
                    }
                }
            }
            const auto r = det.Detect(f, detect::Plane::FromCalibration(f.T_world_cam));
            std::cout << fmt::format("{} frame {}: {}, {} people\n", id, f.index, detect::ToString(r.status), r.people.size());
            auto points = fusion::MaskedPoints(det.cloud(), r.mask, r.people.size());
            for (std::size_t p = 0; p < r.people.size(); ++p) {
                fusion::PersonView v{id, f.T_world_cam, *cam.depth, std::move(points[p])};
                const auto single = est.EstimateSingle(v, {});
                Report(single, fmt::format("{} person {}", id, p), fs::path(o.out) / fmt::format("{}-{:06d}-person{}.png", id, f.index, p));
                if (movenet && single.ok()) cmp.Compare(single.skeleton, fmt::format("{} person {}", id, p));
                const Eigen::Vector2d xy = (f.T_world_cam * r.people[p].centroid_cam).head<2>();
                auto it = std::find_if(people.begin(), people.end(), [&](const Person& q) { return (q.xy - xy).norm() < 0.5; });
                if (it == people.end()) it = people.insert(people.end(), Person{xy, {}});
                it->views.push_back(std::move(v));
            }
        });
    }
    if (!o.no_fuse)
        for (std::size_t p = 0; p < people.size(); ++p)
            if (people[p].views.size() > 1) {
                const std::string what = fmt::format("fused person at ({:.2f}, {:.2f})", people[p].xy.x(), people[p].xy.y());
                const auto fused = est.EstimateFused(people[p].views, {});
                Report(fused, what, fs::path(o.out) / fmt::format("fused-person{}.png", p));
                if (movenet && fused.ok()) cmp.Compare(fused.skeleton, what);
            }
    if (movenet) {
        std::string line;
        for (int j = 0; j < kNumJoints; ++j)
            if (cmp.n[static_cast<std::size_t>(j)])
                line += fmt::format(" {} {:.0f}", JointName(static_cast<Joint>(j)),
                                    1000 * cmp.sum[static_cast<std::size_t>(j)] / cmp.n[static_cast<std::size_t>(j)]);
        std::cout << fmt::format("depth against RGB skeletons ({} RGB skeletons), mean per joint (mm):{}\n", cmp.rgb.size(),
                                 line.empty() ? " none matched" : line);
    }
    return kOk;
}

}  // namespace

void AddSkeletonCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<SkeletonOptions>();
    CLI::App* cmd = app.add_subcommand(
        "skeleton",
        "The depth-only skeleton (docs/skeleton-depth.md): people found by the depth people detector, their points "
        "labelled by the body-part forest, joints; on one frame of a recording's cameras (single view per camera and "
        "fused over the cameras), a depth image (floor by RANSAC) or a segmented person cloud. Draws the depth or "
        "virtual depth image, the part labels and the joints into one PNG per person under --out.");
    cmd->add_option("--recording", o->recording, "recording folder")->check(CLI::ExistingDirectory);
    cmd->add_option("--camera", o->camera, "only this camera (default: every depth camera)");
    cmd->add_option("--frame", o->frame, "frame number (default: each camera's first)");
    cmd->add_option("--depth", o->depth, "16-bit depth image (instead of --recording)")->check(CLI::ExistingFile);
    cmd->add_option("--pcd", o->pcd, "a segmented person cloud, camera frame (PCD or PLY)")->check(CLI::ExistingFile);
    cmd->add_option("--intrinsics", o->intrinsics, "depth intrinsics (with --depth or --pcd)")->check(CLI::ExistingFile);
    cmd->add_option("--depth-unit-m", o->depth_unit_m, "metres per depth count (with --depth)")->capture_default_str()
        ->check(CLI::Range(1e-6, 1.0));
    cmd->add_option("--camera-height", o->camera_height_m, "expected camera height above the floor for RANSAC (m; 0: unknown)")
        ->capture_default_str();
    cmd->add_option("--forest", o->forest, "body-part forest (default: models/percept/body_parts_forest.bpf)")
        ->check(CLI::ExistingFile);
    cmd->add_option("--stride", o->stride, "classify every n-th pixel")->capture_default_str()->check(CLI::Range(1, 8));
    cmd->add_flag("--no-fuse", o->no_fuse, "single views only");
    cmd->add_flag("--no-classifier", o->no_classifier,
                  "with --recording: keep every person-sized cluster (default: the pipeline's person classifier on "
                  "the camera's color or IR image, as a camera node runs it)");
    cmd->add_flag("--compare-rgb", o->compare_rgb,
                  "with --recording: also find the people in the registered color images (MoveNet, lifted with the "
                  "depth) and print each depth skeleton's per-joint distance to the nearest RGB skeleton (a pseudo "
                  "ground truth on real recordings)");
    cmd->add_option("--out", o->out, "folder for the pictures")->required();
    cmd->callback([&run, o] {
        const int inputs = !o->recording.empty() + !o->depth.empty() + !o->pcd.empty();
        if (inputs != 1) throw CLI::ValidationError("give one of --recording, --depth or --pcd");
        if (o->recording.empty() && o->intrinsics.empty()) throw CLI::ValidationError("--depth and --pcd need --intrinsics");
        run = [o] { return RunSkeleton(*o); };
    });
}

std::shared_ptr<const fusion::BodyPartForest> LoadBodyPartForest(const std::string& file) {
    const std::filesystem::path path = file.empty() ? nn::FindModelFile("percept/body_parts_forest.bpf") : std::filesystem::path(file);
    return std::make_shared<const fusion::BodyPartForest>(fusion::BodyPartForest::Load(path));
}

int RunSkeletonDepthEval(const SkeletonDepthEvalOptions& o) {
    const auto forest = LoadBodyPartForest(o.forest);
    std::vector<eval::DepthSkeletonEvalResult> results;
    const auto say = [](const std::string& s) { std::cerr << s << std::endl; };
    for (const auto& name : o.scenarios) {
        eval::DepthSkeletonEvalConfig c;
        c.scenario = FindScenario(name);
        c.duration_s = o.duration_s;
        c.step_s = o.step_s;
        c.skeleton.stride = o.stride;
        results.push_back(eval::RunDepthSkeletonEval(c, forest, say));
        // 1, 2 and 4 cameras of the first scenario with four or more, fused path only; and that
        // scenario with a calibration error, with and without ICP.
        if (o.camera_counts && results.back().cameras >= 4 && results.size() == 1) {
            for (int n : {1, 2}) {
                eval::DepthSkeletonEvalConfig cn = c;
                cn.cameras = n;
                cn.rows_single = false;
                results.push_back(eval::RunDepthSkeletonEval(cn, forest, say));
            }
            eval::DepthSkeletonEvalConfig ce = c;
            ce.rows_single = false;
            ce.calibration_error_m = 0.03;
            ce.calibration_error_deg = 1.5;
            ce.compare_icp = true;
            results.push_back(eval::RunDepthSkeletonEval(ce, forest, say));
        }
    }
    std::string command = "percept eval --skeleton-depth";
    for (const auto& s : o.scenarios) command += " --skeleton-scenario " + s;
    if (o.duration_s > 0) command += fmt::format(" --duration {}", o.duration_s);
    command += fmt::format(" --step {}", o.step_s);
    const std::string md = eval::DepthSkeletonMarkdown(results, command);
    std::cout << md;
    if (!o.out.empty()) {
        std::ofstream(o.out) << md;
        std::cerr << "wrote " << o.out << '\n';
    }
    return kOk;
}

}  // namespace percept::apps
