// percept detect: people detection (ground plane, clusters, HOG + SVM) on a recording's frames,
// or on a depth image or organized PCD file; prints the detections and draws them.
#include "CameraFrames.hpp"
#include "Commands.hpp"
#include "Paths.hpp"

#include "percept/core/Error.hpp"
#include "percept/detect/ClassifierImage.hpp"
#include "percept/detect/FrameDetector.hpp"
#include "percept/detect/PclPeople.hpp"
#include "percept/detect/PeopleDetector.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/PointCloudIo.hpp"
#include "percept/io/Preview.hpp"
#include "percept/io/Recording.hpp"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

struct Options {
    std::string recording, camera, depth, pcd, intrinsics, ir, color, draw;
    std::string classifier, pcl_classifier, image = "auto";
    long long frame = -1;
    bool all = false, no_classifier = false, estimate_ground = false;
    double depth_unit_m = 0.001, camera_height_m = 0, min_confidence = std::numeric_limits<double>::quiet_NaN();
};

std::shared_ptr<const detect::PersonClassifier> LoadClassifier(const Options& o, detect::ImageKind kind) {
    if (o.no_classifier || kind == detect::ImageKind::kNone) return nullptr;
    if (!o.pcl_classifier.empty()) return detect::LoadPclPersonClassifier(o.pcl_classifier);
    const fs::path file = !o.classifier.empty()
                              ? fs::path(o.classifier)
                              : nn::FindModelFile(fmt::format("percept/person_hog_{}.yaml", detect::ToString(kind)));
    return detect::HogSvmClassifier::Load(file);
}

// What --draw draws on: the color image, else the classifier's image, else the depth (or, for
// a cloud without an image, its z) in false color.
ColorImage Picture(const Frame& f, const detect::ByteImage& image, double unit_m, const PointCloud* cloud) {
    if (!f.color.empty()) return f.color;
    if (!image.empty()) {
        ColorImage out(image.width(), image.height(), 3);
        for (int y = 0; y < image.height(); ++y)
            for (int x = 0; x < image.width(); ++x)
                for (int c = 0; c < 3; ++c) out.data()[(std::size_t(y) * image.width() + x) * 3 + c] = image(x, y);
        return out;
    }
    if (f.depth.empty() && cloud) {
        DepthImage z(cloud->width(), cloud->height());
        for (int y = 0; y < cloud->height(); ++y)
            for (int x = 0; x < cloud->width(); ++x) {
                const float d = cloud->Point(static_cast<std::size_t>(y) * cloud->width() + x).z();
                z(x, y) = std::isfinite(d) && d > 0 && d < 65.0f ? static_cast<std::uint16_t>(d * 1000.0f) : 0;
            }
        return io::FalseColorDepth(z, 0.001, 0.5, 8.0);
    }
    return io::FalseColorDepth(f.depth, unit_m, 0.5, 8.0);
}

void Draw(ColorImage& pic, const detect::DetectResult& r, double sx, double sy) {
    cv::Mat m(pic.height(), pic.width(), CV_8UC3, pic.data());
    for (const auto& c : r.candidates) {
        const double h = (c.window.bottom.y() - c.window.top.y()) * sy;
        const cv::Scalar color = c.accepted ? cv::Scalar(0, 220, 0) : cv::Scalar(230, 40, 40);
        const cv::Point p0(int(c.window.centre.x() * sx - h / 4), int(c.window.top.y() * sy));
        const cv::Point p1(int(c.window.centre.x() * sx + h / 4), int(c.window.bottom.y() * sy));
        cv::rectangle(m, p0, p1, color, 2);
        const std::string label = std::isfinite(c.confidence) ? fmt::format("{:.2f}", c.confidence) : "-";
        cv::putText(m, label, p0 + cv::Point(2, -4), cv::FONT_HERSHEY_SIMPLEX, 0.5, color, 1);
    }
}

class DetectRunner {
public:
    DetectRunner(const CameraInfo& cam, const Options& o) : cam_(cam), o_(o) {
        detect::PeopleDetectorConfig dc;
        if (std::isfinite(o.min_confidence)) dc.min_confidence = o.min_confidence;
        else if (!o.pcl_classifier.empty()) dc.min_confidence = -1.5;  // OpenPTrack's threshold for PCL's SVM
        dc.ground.camera_height_prior_m = o.camera_height_m;
        config_ = dc;
    }
    void Run(const Frame& f, const PointCloud* given, bool calibrated, const fs::path& draw) {
        const detect::ImageKind want = o_.image == "color" ? detect::ImageKind::kColor
                                       : o_.image == "ir"  ? detect::ImageKind::kIr
                                                           : detect::ImageKind::kNone;
        const detect::ImageKind kind = detect::AvailableImage(f, want);
        if (want != detect::ImageKind::kNone && kind != want)
            PERCEPT_THROW("--image {}: {} frame {} has no {} image", o_.image, f.camera_id, f.index, o_.image);
        if (kind == detect::ImageKind::kNone && !o_.no_classifier)
            PERCEPT_THROW("{} frame {} has no color or IR image for the person classifier: give --color or --ir "
                          "(registered to the depth), or --no-classifier to accept every person-sized cluster",
                          f.camera_id, f.index);
        if (!detector_) {
            const auto classifier = LoadClassifier(o_, kind);
            detector_.emplace(*cam_.depth, cam_.depth_unit_m, config_, classifier, kind);
            std::cout << "classifier: " << (classifier ? classifier->Describe() : std::string("none")) << "\n";
        }
        std::optional<detect::Plane> ground;
        // A camera at the world origin with the identity pose (an import without calibration)
        // would put the floor through the camera: estimate it from the cloud instead.
        const bool uncalibrated = calibrated && f.T_world_cam.isApprox(Isometry3d::Identity(), 1e-12);
        if (uncalibrated && !warned_identity_) {
            std::cout << f.camera_id << ": the camera pose is the identity (no extrinsic calibration): the floor is "
                                        "estimated from the cloud\n";
            warned_identity_ = true;
        }
        if (calibrated && !uncalibrated && !o_.estimate_ground) ground = detect::Plane::FromCalibration(f.T_world_cam);
        const auto r = detector_->Detect(f, ground, given);
        std::cout << fmt::format("{} frame {}: {}, ground {} (camera {:.2f} m above it), {} voxels, {} clusters, "
                                 "{} candidates ({} rejected by size), {} people\n",
                                 f.camera_id, f.index, detect::ToString(r.status), detect::ToString(r.ground),
                                 r.plane ? r.plane->CameraHeight() : 0.0, r.voxels, r.clusters, r.candidates.size(), r.rejected_size,
                                 r.people.size());
        for (const auto& c : r.candidates) {
            const bool world = calibrated && !uncalibrated;
            const Eigen::Vector3d w = world ? Eigen::Vector3d(f.T_world_cam * c.detection.top_cam) : c.detection.top_cam;
            std::cout << fmt::format("  {} {} ({:.2f}, {:.2f}, {:.2f}) height {:.2f} m, confidence {:.3f}\n",
                                     c.accepted ? "person   " : "rejected ", world ? "world" : "camera", w.x(),
                                     w.y(), w.z(), c.detection.height_m, c.confidence);
        }
        if (!draw.empty()) {
            const detect::ByteImage& image = detector_->image();  // what the classifier saw
            ColorImage pic = Picture(f, image, cam_.depth_unit_m, given);
            Draw(pic, r, double(pic.width()) / (image.empty() ? cam_.depth->width() : image.width()),
                 double(pic.height()) / (image.empty() ? cam_.depth->height() : image.height()));
            io::WriteColor(draw, pic);
            std::cout << "wrote " << draw.string() << "\n";
        }
    }

private:
    const CameraInfo& cam_;
    const Options& o_;
    detect::PeopleDetectorConfig config_;
    std::optional<detect::FrameDetector> detector_;
    bool warned_identity_ = false;
};

int FromFiles(const Options& o) {
    Frame f;
    f.camera_id = "file";
    CameraInfo cam;
    cam.id = "file";
    cam.depth_unit_m = o.depth_unit_m;
    PointCloud pc;
    if (!o.pcd.empty()) {
        pc = io::ReadCloud(o.pcd);
        if (!pc.organized())
            PERCEPT_THROW("{}: the people detector needs an organized cloud (width x height), this one is {}x{}", o.pcd,
                          pc.width(), pc.height());
        cam.depth = io::ReadIntrinsics(o.intrinsics, {pc.width(), pc.height()});
    } else {
        f.depth = io::ReadImage16(o.depth);
        cam.depth = io::ReadIntrinsics(o.intrinsics, {f.depth.width(), f.depth.height()});
    }
    const int w = cam.depth->width(), h = cam.depth->height();
    if (!o.ir.empty()) f.ir = io::ReadImage16(o.ir, {w, h});
    if (!o.color.empty()) {
        f.color = io::ReadColor(o.color, {w, h});
    } else if (!o.pcd.empty() && pc.color_kind() == PointCloud::ColorKind::kRgb) {
        // An organized RGB cloud carries its registered color image: the classifier uses it.
        f.color = ColorImage(w, h, 3);
        std::copy(pc.rgb().begin(), pc.rgb().end(), f.color.data());
        std::cout << o.pcd << ": the cloud's own RGB is the color image\n";
    }
    DetectRunner runner(cam, o);
    runner.Run(f, o.pcd.empty() ? nullptr : &pc, false, o.draw);
    return kOk;
}

int FromRecording(const Options& o) {
    io::RecordingReaderOptions ro;
    if (!o.camera.empty()) ro.cameras = {o.camera};
    io::RecordingReader reader(o.recording, ro);
    const std::string camera = o.camera.empty() ? reader.network().cameras.front().id : o.camera;
    const CameraInfo* cam = reader.network().Find(camera);
    if (!cam) PERCEPT_THROW("{}: no camera '{}'", o.recording, camera);
    if (!cam->has_depth || !cam->depth) PERCEPT_THROW("camera '{}' has no depth stream: people detection needs depth", camera);
    DetectRunner runner(*cam, o);
    if (o.all && !o.draw.empty()) fs::create_directories(o.draw);
    ForCameraFrames(reader, camera, o.frame, o.all, [&](const Frame& f) {
        const fs::path draw = o.draw.empty() ? fs::path()
                              : o.all        ? fs::path(o.draw) / fmt::format("{}_{:06d}.png", camera, f.index)
                                             : fs::path(o.draw);
        runner.Run(f, nullptr, true, draw);
    });
    return kOk;
}

}  // namespace

void AddDetectCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "detect", "Detect people in depth (ground plane, voxel clusters, head-based sub-clusters, HOG + SVM): "
                  "frames of a recording (calibrated ground), or a depth image / organized PCD (ground by RANSAC). "
                  "Prints every candidate and draws them (green: person, red: rejected).");
    cmd->add_option("--recording", o->recording, "recording folder")->check(CLI::ExistingDirectory);
    cmd->add_option("--camera", o->camera, "camera id (default: the first)");
    cmd->add_option("--frame", o->frame, "frame number (default: the first)");
    cmd->add_flag("--all", o->all, "every frame of the camera; --draw is then a folder");
    cmd->add_option("--depth", o->depth, "16-bit depth image (instead of --recording)")->check(CLI::ExistingFile);
    cmd->add_option("--pcd", o->pcd, "organized PCD cloud in the camera frame (instead of --depth)")->check(CLI::ExistingFile);
    cmd->add_option("--intrinsics", o->intrinsics, "depth intrinsics (with --depth or --pcd)")->check(CLI::ExistingFile);
    cmd->add_option("--ir", o->ir, "16-bit IR image registered to the depth")->check(CLI::ExistingFile);
    cmd->add_option("--color", o->color, "color image registered to the depth")->check(CLI::ExistingFile);
    cmd->add_option("--depth-unit-m", o->depth_unit_m, "metres per depth count (with --depth)")->capture_default_str();
    cmd->add_option("--camera-height", o->camera_height_m, "expected camera height above the floor for RANSAC (m; 0: unknown)")
        ->capture_default_str();
    cmd->add_flag("--estimate-ground", o->estimate_ground, "estimate the floor by RANSAC even when calibrated");
    cmd->add_option("--image", o->image, "image for the classifier: auto (color, else IR), color or ir")
        ->check(CLI::IsMember({"auto", "color", "ir"}))->capture_default_str();
    cmd->add_option("--classifier", o->classifier, "percept classifier file (default: models/percept/person_hog_<image>.yaml)");
    cmd->add_option("--pcl-classifier", o->pcl_classifier, "use PCL's trainedLinearSVMForPeopleDetectionWithHOG.yaml instead")
        ->check(CLI::ExistingFile);
    cmd->add_flag("--no-classifier", o->no_classifier, "accept every person-sized cluster");
    cmd->add_option("--min-confidence", o->min_confidence, "classifier threshold (default 0; -1.5 with --pcl-classifier)");
    cmd->add_option("--draw", o->draw, "write a picture of the detections (.png; a folder with --all)");
    cmd->callback([&run, o] {
        const int inputs = !o->recording.empty() + !o->depth.empty() + !o->pcd.empty();
        if (inputs != 1) throw CLI::ValidationError("give one of --recording, --depth or --pcd");
        if (o->recording.empty() && o->intrinsics.empty()) throw CLI::ValidationError("--depth and --pcd need --intrinsics");
        run = [o] { return o->recording.empty() ? FromFiles(*o) : FromRecording(*o); };
    });
}

}  // namespace percept::apps
