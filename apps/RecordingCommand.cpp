// percept recording inspect | import: look into recordings and make them from image files.
#include "Commands.hpp"

#include "percept/core/Error.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/CalibrationFormats.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/Import.hpp"
#include "percept/io/Recording.hpp"
#include "percept/io/RosbagImport.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

namespace percept::apps {
namespace {

namespace fs = std::filesystem;

struct InspectOptions {
    std::string dir;
    bool check = false;
};

struct ImportOptions {
    std::string depth, color, ir, intrinsics, color_intrinsics, out;
    std::string rosbag, world_frame = "world";
    std::size_t max_frames = 0;
    std::string camera = "cam0";
    std::string sensor = "generic";
    std::string section = "depth";
    long long stamp_ns = 0;
    double depth_unit_m = 0.001;
    bool overwrite = false;
};

std::string Streams(const CameraInfo& c) {
    std::string s;
    if (c.has_depth) s += "depth ";
    if (c.has_color) s += "color ";
    if (c.has_ir) s += "ir ";
    if (!s.empty()) s.pop_back();
    return s;
}

int Inspect(const InspectOptions& o) {
    io::RecordingReaderOptions ro;
    ro.skip_unreadable = o.check;
    io::RecordingReader reader(o.dir, ro);
    const NetworkInfo& net = reader.network();
    // In double: the difference of stamps at the int64 extremes would overflow.
    const double span = (static_cast<double>(reader.LastStamp()) - static_cast<double>(reader.FirstStamp())) * 1e-9;
    std::cout << fmt::format("recording {} '{}': {} camera(s), {} frames, {:.3f} s\n", o.dir,
                             net.name, net.cameras.size(), reader.FrameCount(), span);
    for (const CameraInfo& c : net.cameras) {
        const auto& idx = reader.Index(c.id);
        // The measured rate, when the stamps allow one (a single frame, equal stamps or stamps
        // at the int64 extremes give none: no "inf Hz" or negative rates).
        double measured = 0;
        if (idx.size() > 1 && idx.back().stamp_ns > idx.front().stamp_ns) {
            const double span_s = (static_cast<double>(idx.back().stamp_ns) - static_cast<double>(idx.front().stamp_ns)) * 1e-9;
            measured = std::isfinite(span_s) && span_s > 0 ? double(idx.size() - 1) / span_s : 0;
        }
        std::cout << fmt::format("  {}: {} [{}], {}, nominal {:.1f} Hz, {} frames", c.id, c.sensor,
                                 Streams(c), c.mount == Mount::kFixed ? "fixed" : "on the robot",
                                 c.rate_hz, idx.size());
        if (measured > 0 && std::isfinite(measured)) std::cout << fmt::format(" ({:.2f} Hz measured)", measured);
        std::cout << '\n';
        if (c.depth) std::cout << "      depth " << c.depth->ToString() << '\n';
        if (c.color) std::cout << "      color " << c.color->ToString() << '\n';
    }
    if (reader.HasGroundTruth()) {
        const auto truth = reader.ReadGroundTruth();
        std::cout << fmt::format("  ground truth: {} stamps\n", truth.size());
    }
    if (reader.HasMap()) {
        const OccupancyGrid map = reader.ReadMap();
        std::cout << fmt::format("  map: {}x{} cells at {} m\n", map.width(), map.height(),
                                 map.resolution_m());
    }
    if (!reader.robot_trajectory().empty()) {
        std::cout << fmt::format("  robot: {} poses\n", reader.robot_trajectory().size());
    }
    if (o.check) {
        std::size_t loaded = 0;
        while (reader.Next()) ++loaded;
        std::cout << fmt::format("  check: {} frames read, {} unreadable\n", loaded,
                                 reader.skipped_frames());
        if (reader.skipped_frames() > 0) return kFailure;
    }
    return kOk;
}

int ImportBag(const ImportOptions& o) {
    io::RosbagImportOptions bo;
    bo.world_frame = o.world_frame;
    bo.max_frames = o.max_frames;
    bo.overwrite = o.overwrite;
    const io::RosbagImportStats s = io::ImportRosbag(o.rosbag, o.out, bo);
    std::cout << fmt::format("wrote {}: {} camera(s) from {} ({} messages)\n", o.out, s.network.cameras.size(), o.rosbag, s.messages);
    for (std::size_t i = 0; i < s.network.cameras.size(); ++i) {
        const CameraInfo& c = s.network.cameras[i];
        const Eigen::Vector3d t = c.T_world_cam.translation();
        std::cout << fmt::format("  {} [{}] {} frames at {:.2f} Hz, at ({:.3f}, {:.3f}, {:.3f}) m\n", c.id, Streams(c), s.frames[i],
                                 c.rate_hz, t.x(), t.y(), t.z());
    }
    for (const auto& note : s.notes) std::cout << "  note: " << note << '\n';
    return kOk;
}

int Import(const ImportOptions& o) {
    if (!o.rosbag.empty()) return ImportBag(o);
    if (o.depth.empty() || o.intrinsics.empty()) PERCEPT_THROW("recording import needs --depth and --intrinsics (or --rosbag)");
    Frame frame;
    frame.depth = io::ReadImage16(o.depth);
    const io::ExpectedSize depth_size{frame.depth.width(), frame.depth.height()};
    CameraInfo cam;
    cam.id = o.camera;
    cam.sensor = o.sensor;
    cam.depth_unit_m = o.depth_unit_m;
    cam.has_depth = true;
    cam.has_color = !o.color.empty();
    cam.has_ir = !o.ir.empty();
    cam.depth = io::ReadIntrinsics(o.intrinsics, depth_size, o.section);
    if (cam.has_color) {
        frame.color = io::ReadColor(o.color);
        if (!o.color_intrinsics.empty()) {
            cam.color = io::ReadIntrinsics(o.color_intrinsics,
                                           {frame.color.width(), frame.color.height()}, "rgb");
        } else {
            // No separate calibration: the color image is taken as registered to the depth.
            cam.color = cam.depth->Resized(frame.color.width(), frame.color.height());
        }
    }
    if (cam.has_ir) frame.ir = io::ReadImage16(o.ir, depth_size);
    NetworkInfo net;
    net.name = fs::path(o.out).filename().string();
    net.cameras.push_back(cam);
    io::RecordingWriterOptions wo;
    wo.overwrite = o.overwrite;
    io::RecordingWriter writer(o.out, net, wo);
    frame.camera_id = cam.id;
    frame.stamp_ns = o.stamp_ns;
    writer.Write(frame);
    writer.Close();
    std::cout << fmt::format("wrote {}: camera {} ({}), 1 frame\n", o.out, cam.id,
                             cam.depth->ToString());
    return kOk;
}

struct CalibrationOptions {
    std::vector<std::string> in, types;
    std::string format, out;
    double unit_m = 1.0;
};

NetworkInfo ReadCalibration(const CalibrationOptions& o) {
    if (o.format == "opencv") return io::ReadOpenCvCalibration({o.in.begin(), o.in.end()}, o.unit_m);
    if (o.in.size() != 1) PERCEPT_THROW("--format {} reads one file, not {}", o.format, o.in.size());
    return o.format == "shelf" ? io::ReadShelfCalibration(o.in[0]) : io::ReadPanopticCalibration(o.in[0], o.types);
}

int ConvertCalibration(const CalibrationOptions& o) {
    const NetworkInfo net = ReadCalibration(o);
    io::WriteNetworkYaml(o.out, net);
    std::cout << fmt::format("wrote {}: {} cameras from {} ({})\n", o.out, net.cameras.size(), fmt::join(o.in, ", "),
                             o.format);
    for (const CameraInfo& c : net.cameras) {
        const Eigen::Vector3d p = c.T_world_cam.translation();
        std::cout << fmt::format("  {} {} at ({:.3f}, {:.3f}, {:.3f}) m\n", c.id, c.color->ToString(), p.x(), p.y(), p.z());
    }
    return kOk;
}

struct ImportCamerasOptions {
    CalibrationOptions calibration;
    std::string network, out;
    std::vector<std::string> color, depth, stamps;
    std::string stamp_unit = "s";
    io::CameraImportOptions import;
    bool jpeg = false;
};

// "ID=PATH" pairs into per-camera sources, in the order the cameras were first named.
std::vector<io::CameraImages> CameraSources(const ImportCamerasOptions& o) {
    std::vector<io::CameraImages> out;
    enum Slot { kColor, kDepth, kStamps };
    auto add = [&](const std::string& arg, Slot which) {
        const auto eq = arg.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
            PERCEPT_THROW("'{}': expected CAMERA=PATH", arg);
        const std::string id = arg.substr(0, eq);
        auto it = std::find_if(out.begin(), out.end(), [&](const io::CameraImages& c) { return c.camera_id == id; });
        if (it == out.end()) it = out.insert(out.end(), io::CameraImages{id, {}, {}, {}});
        fs::path& slot = which == kColor ? it->color : which == kDepth ? it->depth : it->stamps;
        const char* option = which == kColor ? "--color" : which == kDepth ? "--depth" : "--stamps";
        if (!slot.empty()) PERCEPT_THROW("camera '{}' is given {} twice", id, option);
        slot = arg.substr(eq + 1);
    };
    for (const auto& a : o.color) add(a, kColor);
    for (const auto& a : o.depth) add(a, kDepth);
    for (const auto& a : o.stamps) add(a, kStamps);
    for (const auto& c : out)
        if (c.color.empty() && c.depth.empty())
            PERCEPT_THROW("camera '{}' has --stamps but neither --color nor --depth", c.camera_id);
    return out;
}

int ImportCameras(const ImportCamerasOptions& o) {
    const NetworkInfo calibration = !o.network.empty() ? io::ReadNetworkYaml(o.network) : ReadCalibration(o.calibration);
    io::CameraImportOptions io_options = o.import;
    if (o.jpeg) io_options.writer.color_extension = ".jpg";
    if (!io::ParseStampUnit(o.stamp_unit, io_options.stamp_unit))
        PERCEPT_THROW("--stamp-unit {}: expected s, ms, us or ns", o.stamp_unit);
    const io::CameraImportSummary s = io::ImportCameras(calibration, CameraSources(o), o.out, io_options);
    std::cout << fmt::format("wrote {}: {} camera(s)\n", o.out, s.network.cameras.size());
    for (std::size_t i = 0; i < s.network.cameras.size(); ++i) {
        const CameraInfo& c = s.network.cameras[i];
        std::cout << fmt::format("  {} [{}] {} frames at {:.2f} Hz\n", c.id, Streams(c), s.frames[i], c.rate_hz);
    }
    if (!s.not_imported.empty())
        std::cout << fmt::format("  not imported (no images given): {}\n", fmt::join(s.not_imported, ", "));
    return kOk;
}

}  // namespace

void AddRecordingCommand(CLI::App& app, Runner& run) {
    CLI::App* cmd = app.add_subcommand(
        "recording", "Inspect recordings and make them from image files (docs/recording.md).");
    cmd->require_subcommand(1);

    auto in = std::make_shared<InspectOptions>();
    CLI::App* inspect = cmd->add_subcommand(
        "inspect", "Print a recording's cameras, frame counts, rates, ground truth and map.");
    inspect->add_option("dir", in->dir, "recording folder")->required();
    inspect->add_flag("--check", in->check,
                      "also decode every image and report unreadable frames (exit 1 if any)");
    inspect->callback([&run, in] { run = [in] { return Inspect(*in); }; });

    auto im = std::make_shared<ImportOptions>();
    CLI::App* import = cmd->add_subcommand(
        "import", "Make a one-frame recording from a depth image (16-bit PNG or TIFF), optional "
                  "color and IR images, and an intrinsics file (percept YAML, ROS camera_info "
                  "YAML or PCL grabber XML); the camera pose is the identity. Or a whole recording from a "
                  "ROS 1 bag (--rosbag): sensor_msgs/Image depth and color, their camera_info, /tf for the poses.");
    import->add_option("--rosbag", im->rosbag, "a ROS 1 bag to import (docs/recording.md)")->check(CLI::ExistingFile);
    import->add_option("--world-frame", im->world_frame, "with --rosbag: the tf frame that is the world (z up)")
        ->capture_default_str();
    import->add_option("--frames", im->max_frames, "with --rosbag: at most this many frames per camera (0: all)")
        ->capture_default_str();
    import->add_option("--depth", im->depth, "16-bit depth image")->check(CLI::ExistingFile);
    import->add_option("--intrinsics", im->intrinsics, "depth intrinsics file")->check(CLI::ExistingFile);
    import->add_option("--color", im->color, "8-bit color image")->check(CLI::ExistingFile);
    import->add_option("--color-intrinsics", im->color_intrinsics,
                       "color intrinsics (default: the depth intrinsics, scaled)")
        ->check(CLI::ExistingFile);
    import->add_option("--ir", im->ir, "16-bit infrared image")->check(CLI::ExistingFile);
    import->add_option("--out", im->out, "recording folder to create")->required();
    import->add_option("--camera", im->camera, "camera id")->capture_default_str();
    import->add_option("--sensor", im->sensor, "sensor model name")->capture_default_str();
    import->add_option("--xml-section", im->section,
                       "section of a PCL grabber XML to read (depth or rgb)")
        ->capture_default_str()->check(CLI::IsMember({"depth", "rgb"}));
    import->add_option("--stamp-ns", im->stamp_ns, "stamp of the frame")->capture_default_str();
    import->add_option("--depth-unit-m", im->depth_unit_m, "metres per depth count")
        ->capture_default_str()->check(Positive());
    import->add_flag("--overwrite", im->overwrite, "replace a recording already in --out");
    import->callback([&run, im] { run = [im] { return Import(*im); }; });

    auto co = std::make_shared<CalibrationOptions>();
    CLI::App* calib = cmd->add_subcommand(
        "calibration", "Convert another tool's multi-camera calibration to a percept network.yaml (RGB cameras, "
                       "world z up, metres): the Shelf / 4D Association calibration.json, CMU Panoptic's "
                       "calibration_<sequence>.json (cm, y down; turned and scaled), or OpenCV YAML/XML files, one "
                       "per camera (X_cam = R X_world + t). docs/recording.md.");
    calib->add_option("file", co->in, "the calibration file (opencv: one file per camera)")
        ->required()->check(CLI::ExistingFile);
    calib->add_option("--format", co->format, "shelf, panoptic or opencv")
        ->required()->check(CLI::IsMember({"shelf", "panoptic", "opencv"}));
    calib->add_option("--unit-m", co->unit_m, "opencv: metres per unit of the translation (0.001 for mm)")
        ->capture_default_str()->check(Positive());
    calib->add_option("--types", co->types, "panoptic: camera types to keep (hd, vga, kinect-color; default all)");
    calib->add_option("--out", co->out, "network.yaml to write")->required();
    calib->callback([&run, co] { run = [co] { return ConvertCalibration(*co); }; });

    auto mc = std::make_shared<ImportCamerasOptions>();
    CLI::App* multi = cmd->add_subcommand(
        "import-cameras",
        "Make a recording from several cameras' images at once: per camera a folder of images or a video for color "
        "and a folder of 16-bit images for depth, with one calibration (a percept network.yaml, or another tool's "
        "format as `recording calibration` reads it). Frame i is stamped at i / rate, or at the i-th time of the "
        "camera's --stamps file. docs/recording.md.");
    auto* network = multi->add_option("--network", mc->network, "percept network.yaml with every camera")
                        ->check(CLI::ExistingFile);
    multi->add_option("--calibration", mc->calibration.in, "instead of --network: other calibration file(s)")
        ->check(CLI::ExistingFile)->excludes(network);
    multi->add_option("--format", mc->calibration.format, "format of --calibration: shelf, panoptic or opencv")
        ->check(CLI::IsMember({"shelf", "panoptic", "opencv"}));
    multi->add_option("--unit-m", mc->calibration.unit_m, "opencv: metres per unit of the translation")
        ->capture_default_str()->check(Positive());
    multi->add_option("--types", mc->calibration.types, "panoptic: camera types to keep");
    multi->add_option("--color", mc->color, "CAMERA=FOLDER or CAMERA=VIDEO (repeat per camera)");
    multi->add_option("--depth", mc->depth, "CAMERA=FOLDER of 16-bit depth images (repeat per camera)");
    multi->add_option("--stamps", mc->stamps,
                      "CAMERA=FILE of capture times, one per frame and line, on a clock the cameras share "
                      "(repeat per camera; '#' lines skipped)");
    multi->add_option("--stamp-unit", mc->stamp_unit, "unit of the --stamps times: s, ms, us or ns")
        ->capture_default_str()->check(CLI::IsMember({"s", "ms", "us", "ns"}));
    multi->add_option("--rate", mc->import.rate_hz, "frame rate of every camera (Hz; 0: each camera's from the calibration)")
        ->capture_default_str()->check(NonNegative());
    multi->add_option("--first-stamp-ns", mc->import.first_stamp_ns, "stamp of the first frames")->capture_default_str();
    multi->add_option("--frames", mc->import.max_frames, "at most this many frames per camera (0: all)")
        ->capture_default_str();
    multi->add_flag("--jpeg", mc->jpeg, "store color as JPEG (quality 95) instead of PNG");
    multi->add_option("--out", mc->out, "recording folder to create")->required();
    multi->add_flag("--overwrite", mc->import.writer.overwrite, "replace a recording already in --out");
    multi->callback([&run, mc] {
        if (mc->network.empty() && (mc->calibration.in.empty() || mc->calibration.format.empty()))
            throw CLI::ValidationError("import-cameras", "give --network, or --calibration with --format");
        if (mc->color.empty() && mc->depth.empty())
            throw CLI::ValidationError("import-cameras", "give --color or --depth for at least one camera");
        run = [mc] { return ImportCameras(*mc); };
    });
}

}  // namespace percept::apps
