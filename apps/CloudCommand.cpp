// percept cloud: depth images (of a recording, or files) to PCD/PLY point clouds.
#include "CameraFrames.hpp"
#include "Commands.hpp"

#include "percept/cloud/CloudGenerator.hpp"
#include "percept/cloud/DepthFilter.hpp"
#include "percept/cloud/Registration.hpp"
#include "percept/core/Error.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/PointCloudIo.hpp"
#include "percept/io/Recording.hpp"

#include <fmt/format.h>

#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

struct Options {
    std::string recording, camera, depth, intrinsics, ir, color, out;
    std::string color_mode = "auto", device = "cpu";
    long long frame = -1;
    bool all = false, filter = false, world = false, ascii = false;
    double depth_unit_m = 0.001, min_range_m = 0.3, max_range_m = 10.0;
};

cloud::CloudColor ChooseColor(const std::string& mode, bool has_ir, bool has_color) {
    if (mode == "none") return cloud::CloudColor::kNone;
    if (mode == "ir") {
        if (!has_ir) PERCEPT_THROW("--color ir, but there is no IR image");
        return cloud::CloudColor::kIr;
    }
    if (mode == "rgb") {
        if (!has_color) PERCEPT_THROW("--color rgb, but there is no color image");
        return cloud::CloudColor::kRgb;
    }
    return has_color ? cloud::CloudColor::kRgb : has_ir ? cloud::CloudColor::kIr : cloud::CloudColor::kNone;
}

// Everything needed to turn one camera's frames into clouds.
class Converter {
public:
    Converter(const CameraInfo& cam, const Options& o, bool has_ir, bool has_color) : cam_(cam), o_(o) {
        cloud::CloudConfig cc;
        cc.device = o.device == "cuda" ? cloud::Device::kCuda : cloud::Device::kCpu;
        cc.depth_unit_m = cam.depth_unit_m;
        cc.min_range_m = o.min_range_m;
        cc.max_range_m = o.max_range_m;
        cc.color = ChooseColor(o.color_mode, has_ir, has_color);
        generator_ = std::make_unique<cloud::CloudGenerator>(*cam.depth, cc);
        if (o.filter) {
            cloud::DepthFilterConfig fc;
            fc.depth_unit_m = cam.depth_unit_m;
            fc.min_range_m = o.min_range_m;
            fc.max_range_m = o.max_range_m;
            filter_ = std::make_unique<cloud::DepthFilter>(fc);
        }
        registered_needed_ = cc.color == cloud::CloudColor::kRgb &&
                             (*cam.color != *cam.depth || !cam.T_cam_color.isApprox(Isometry3d::Identity()));
        if (registered_needed_) {
            registration_ = std::make_unique<cloud::ColorRegistration>(*cam.depth, *cam.color, cam.T_cam_color.inverse());
            cloud::CloudConfig plain = cc;
            plain.color = cloud::CloudColor::kNone;
            geometry_ = std::make_unique<cloud::CloudGenerator>(*cam.depth, plain);
        }
    }

    void Convert(const Frame& f, const fs::path& out) {
        const DepthImage* depth = &f.depth;
        if (filter_) {
            filter_->Apply(f.depth, filtered_);
            depth = &filtered_;
        }
        const ColorImage* color = f.color.empty() ? nullptr : &f.color;
        if (registered_needed_) {
            geometry_->Process(*depth, nullptr, nullptr, cloud_);
            registration_->Register(cloud_, f.color, registered_);
            color = &registered_;
        }
        generator_->Process(*depth, f.ir.empty() ? nullptr : &f.ir, color, cloud_);
        if (o_.world) cloud_.Transform(f.T_world_cam);
        io::WriteCloud(out, cloud_, o_.ascii ? io::CloudEncoding::kAscii : io::CloudEncoding::kBinary);
        std::cout << fmt::format("wrote {}: {} points, {} valid\n", out.string(), cloud_.size(), cloud_.CountValid());
    }

private:
    const CameraInfo& cam_;
    const Options& o_;
    std::unique_ptr<cloud::CloudGenerator> generator_, geometry_;
    std::unique_ptr<cloud::DepthFilter> filter_;
    std::unique_ptr<cloud::ColorRegistration> registration_;
    bool registered_needed_ = false;
    DepthImage filtered_;
    ColorImage registered_;
    PointCloud cloud_;
};

int FromFiles(const Options& o) {
    Frame f;
    f.depth = io::ReadImage16(o.depth);
    CameraInfo cam;
    cam.id = "cam0";
    cam.depth_unit_m = o.depth_unit_m;
    cam.depth = io::ReadIntrinsics(o.intrinsics, {f.depth.width(), f.depth.height()});
    if (!o.ir.empty()) f.ir = io::ReadImage16(o.ir, {f.depth.width(), f.depth.height()});
    if (!o.color.empty()) {
        f.color = io::ReadColor(o.color);
        if (f.color.width() != f.depth.width() || f.color.height() != f.depth.height()) {
            PERCEPT_THROW("{}: the color image is {}x{}, not registered to the {}x{} depth image", o.color,
                          f.color.width(), f.color.height(), f.depth.width(), f.depth.height());
        }
        cam.color = cam.depth;
    }
    Converter conv(cam, o, !f.ir.empty(), !f.color.empty());
    conv.Convert(f, o.out);
    return kOk;
}

int FromRecording(const Options& o) {
    io::RecordingReaderOptions ro;
    if (!o.camera.empty()) ro.cameras = {o.camera};
    io::RecordingReader reader(o.recording, ro);
    const std::string camera = o.camera.empty() ? reader.network().cameras.front().id : o.camera;
    const CameraInfo& cam = *reader.network().Find(camera);
    PERCEPT_ENSURE(cam.has_depth, "camera '{}' has no depth stream", camera);
    Converter conv(cam, o, cam.has_ir, cam.has_color);
    if (o.all) fs::create_directories(o.out);
    ForCameraFrames(reader, camera, o.frame, o.all, [&](const Frame& f) {
        conv.Convert(f, o.all ? fs::path(o.out) / fmt::format("{}_{:06d}.pcd", camera, f.index) : fs::path(o.out));
    });
    return kOk;
}

}  // namespace

void AddCloudCommand(CLI::App& app, Runner& run) {
    auto o = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand(
        "cloud", "Turn depth images into point clouds (PCD or PLY, by the extension of --out): one "
                 "frame or all frames of a recording's camera, or a depth image file.");
    cmd->add_option("--recording", o->recording, "recording folder")->check(CLI::ExistingDirectory);
    cmd->add_option("--camera", o->camera, "camera id (default: the first)");
    cmd->add_option("--frame", o->frame, "frame number (default: the first)");
    cmd->add_flag("--all", o->all, "every frame of the camera; --out is then a folder");
    cmd->add_option("--depth", o->depth, "16-bit depth image (instead of --recording)")->check(CLI::ExistingFile);
    cmd->add_option("--intrinsics", o->intrinsics, "depth intrinsics file (with --depth)")->check(CLI::ExistingFile);
    cmd->add_option("--ir", o->ir, "16-bit IR image (with --depth)")->check(CLI::ExistingFile);
    cmd->add_option("--color", o->color, "color image registered to the depth (with --depth)")->check(CLI::ExistingFile);
    cmd->add_option("--depth-unit-m", o->depth_unit_m, "metres per depth count (with --depth)")->capture_default_str();
    cmd->add_option("--out", o->out, "output .pcd or .ply (a folder with --all)")->required();
    cmd->add_option("--point-color", o->color_mode, "auto, none, ir (contrast-rescaled) or rgb")
        ->check(CLI::IsMember({"auto", "none", "ir", "rgb"}))->capture_default_str();
    cmd->add_option("--device", o->device, "cpu or cuda")->check(CLI::IsMember({"cpu", "cuda"}))->capture_default_str();
    cmd->add_flag("--filter", o->filter, "remove flying pixels and smooth (edge-aware) first");
    cmd->add_flag("--world", o->world, "express the points in the world frame (T_world_cam)");
    cmd->add_flag("--ascii", o->ascii, "ascii instead of binary files");
    cmd->add_option("--min-range", o->min_range_m, "nearer depth is invalid (m)")->capture_default_str();
    cmd->add_option("--max-range", o->max_range_m, "farther depth is invalid (m)")->capture_default_str();
    cmd->callback([&run, o] {
        const bool rec = !o->recording.empty(), file = !o->depth.empty();
        if (rec == file) throw CLI::ValidationError("give either --recording or --depth");
        if (file && o->intrinsics.empty()) throw CLI::ValidationError("--depth needs --intrinsics");
        run = [o, rec] { return rec ? FromRecording(*o) : FromFiles(*o); };
    });
}

}  // namespace percept::apps
