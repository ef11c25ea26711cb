#include "percept/core/Error.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/OccupancyMapIo.hpp"
#include "percept/io/Recording.hpp"

#include <Eigen/Geometry>

#include <mutex>
#include <optional>
#include <vector>

namespace percept::io {

namespace fs = std::filesystem;

struct RecordingWriter::CameraStream {
    const CameraInfo* info = nullptr;
    fs::path dir;
    std::mutex mutex;  // serializes this camera's writes
    std::ofstream index;
    std::ofstream truth;
    bool any = false;
    Stamp last_stamp = 0;
    std::int64_t last_index = 0;
};

namespace {

void MakeDir(const fs::path& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) PERCEPT_THROW("{}: cannot create the folder: {}", dir.string(), ec.message());
}

void CheckSize(const Frame& f, const char* stream, int w, int h, int channels,
               const Intrinsics& k) {
    if (w != k.width() || h != k.height() || channels < 1) {
        PERCEPT_THROW("camera '{}' frame {}: {} image is {}x{}, the camera's intrinsics say {}x{}",
                      f.camera_id, f.index, stream, w, h, k.width(), k.height());
    }
}

}  // namespace

RecordingWriter::RecordingWriter(const fs::path& dir, NetworkInfo network,
                                 RecordingWriterOptions options)
    : dir_(dir), network_(std::move(network)), options_(std::move(options)) {
    network_.Validate();
    PERCEPT_ENSURE(!network_.cameras.empty(), "a recording needs at least one camera");
    PERCEPT_ENSURE(options_.color_extension == ".png" || options_.color_extension == ".jpg",
                   "color_extension must be .png or .jpg, got '{}'", options_.color_extension);
    if (fs::exists(dir_)) {
        PERCEPT_ENSURE(fs::is_directory(dir_), "{}: exists and is not a folder", dir_.string());
        // A recording is a folder whose network.yaml parses and whose cameras have indexes; a
        // network.yaml alone (even an empty one) does not make a folder one.
        std::optional<NetworkInfo> old;
        if (fs::is_regular_file(dir_ / "network.yaml")) {
            try {
                old = ReadNetworkYaml(dir_ / "network.yaml");
                for (const CameraInfo& cam : old->cameras)
                    if (!fs::is_regular_file(dir_ / cam.id / "index.csv")) old.reset();
            } catch (const Error&) {
                old.reset();
            }
        }
        const bool empty = fs::is_empty(dir_);
        if (!empty && !old) {
            PERCEPT_THROW("{}: the folder is not empty and holds no recording; choose another",
                          dir_.string());
        }
        if (old && !options_.overwrite) {
            PERCEPT_THROW("{}: already holds a recording (use overwrite to replace it)",
                          dir_.string());
        }
        if (old) {
            // Only what the format owns goes; anything else the user keeps there stays.
            std::vector<fs::path> owned = {dir_ / "network.yaml", dir_ / "groundtruth", dir_ / "robot", dir_ / "map"};
            for (const CameraInfo& cam : old->cameras)
                for (const char* part : {"index.csv", "depth", "color", "ir"}) owned.push_back(dir_ / cam.id / part);
            std::error_code ec;
            for (const fs::path& p : owned) {
                fs::remove_all(p, ec);
                if (ec) PERCEPT_THROW("{}: cannot clear the old recording: {}", p.string(), ec.message());
            }
            for (const CameraInfo& cam : old->cameras)
                if (fs::is_directory(dir_ / cam.id) && fs::is_empty(dir_ / cam.id)) fs::remove(dir_ / cam.id, ec);
        }
    }
    MakeDir(dir_);
    WriteNetworkYaml(dir_ / "network.yaml", network_);
    for (const CameraInfo& cam : network_.cameras) {
        auto s = std::make_unique<CameraStream>();
        s->info = &cam;
        s->dir = dir_ / cam.id;
        MakeDir(s->dir);
        if (cam.has_depth) MakeDir(s->dir / "depth");
        if (cam.has_color) MakeDir(s->dir / "color");
        if (cam.has_ir) MakeDir(s->dir / "ir");
        s->index.open(s->dir / "index.csv", std::ios::trunc);
        if (!s->index) PERCEPT_THROW("{}: cannot create the index", (s->dir / "index.csv").string());
        s->index << "index,stamp_ns,depth,color,ir\n";
        streams_.push_back(std::move(s));
    }
}

RecordingWriter::~RecordingWriter() {
    try {
        Close();
    } catch (...) {
        // Destructors do not throw; Close() reports errors when called explicitly.
    }
}

RecordingWriter::CameraStream& RecordingWriter::StreamFor(const std::string& camera_id) {
    for (auto& s : streams_) {
        if (s->info->id == camera_id) return *s;
    }
    PERCEPT_THROW("frame from camera '{}', which is not in the recording's network", camera_id);
}

void RecordingWriter::Write(const Frame& f) {
    PERCEPT_ENSURE(!closed_, "the recording {} is closed", dir_.string());
    CameraStream& s = StreamFor(f.camera_id);
    std::lock_guard<std::mutex> lock(s.mutex);
    const CameraInfo& cam = *s.info;
    if (s.any) {
        PERCEPT_ENSURE(f.stamp_ns > s.last_stamp && f.index > s.last_index,
                       "camera '{}': frame {} at {} ns comes after frame {} at {} ns; stamps and "
                       "frame numbers must increase",
                       cam.id, f.index, f.stamp_ns, s.last_index, s.last_stamp);
    }
    PERCEPT_ENSURE(f.index >= 0, "camera '{}': negative frame number {}", cam.id, f.index);
    const std::string name = fmt::format("{:06d}", f.index);
    std::string depth_file, color_file, ir_file;
    if (!f.depth.empty()) {
        PERCEPT_ENSURE(cam.has_depth, "camera '{}' has no depth stream", cam.id);
        CheckSize(f, "depth", f.depth.width(), f.depth.height(), f.depth.channels(), *cam.depth);
        depth_file = "depth/" + name + ".png";
        WriteImage16(s.dir / depth_file, f.depth);
    }
    if (!f.color.empty()) {
        PERCEPT_ENSURE(cam.has_color, "camera '{}' has no color stream", cam.id);
        CheckSize(f, "color", f.color.width(), f.color.height(), f.color.channels(), *cam.color);
        color_file = "color/" + name + options_.color_extension;
        WriteColor(s.dir / color_file, f.color);
    }
    if (!f.ir.empty()) {
        PERCEPT_ENSURE(cam.has_ir, "camera '{}' has no IR stream", cam.id);
        CheckSize(f, "ir", f.ir.width(), f.ir.height(), f.ir.channels(), *cam.depth);
        ir_file = "ir/" + name + ".png";
        WriteImage16(s.dir / ir_file, f.ir);
    }
    s.index << f.index << ',' << f.stamp_ns << ',' << depth_file << ',' << color_file << ','
            << ir_file << '\n';
    if (!s.index) PERCEPT_THROW("{}: cannot append to the index", (s.dir / "index.csv").string());
    s.any = true;
    s.last_stamp = f.stamp_ns;
    s.last_index = f.index;
    ++frames_written_;
}

void RecordingWriter::WriteGroundTruth(const GroundTruthFrame& truth) {
    PERCEPT_ENSURE(!closed_, "the recording {} is closed", dir_.string());
    if (!truth_.is_open()) {
        MakeDir(dir_ / "groundtruth");
        truth_.open(dir_ / "groundtruth" / "people.jsonl", std::ios::trunc);
    } else {
        PERCEPT_ENSURE(truth.stamp_ns > last_truth_ns_,
                       "ground truth stamps must increase: {} after {}", truth.stamp_ns,
                       last_truth_ns_);
    }
    truth_ << GroundTruthToJson(truth) << '\n';
    if (!truth_) PERCEPT_THROW("{}: cannot write the ground truth", dir_.string());
    last_truth_ns_ = truth.stamp_ns;
}

void RecordingWriter::WriteCameraTruth(const std::string& camera_id, const CameraTruthFrame& t) {
    PERCEPT_ENSURE(!closed_, "the recording {} is closed", dir_.string());
    CameraStream& s = StreamFor(camera_id);
    std::lock_guard<std::mutex> lock(s.mutex);
    const fs::path dir = dir_ / "groundtruth" / camera_id;
    if (!s.truth.is_open()) {
        MakeDir(dir / "parts");
        MakeDir(dir / "people");
        s.truth.open(dir / "truth.jsonl", std::ios::trunc);
        if (!s.truth) PERCEPT_THROW("{}: cannot create", (dir / "truth.jsonl").string());
    }
    const std::string name = fmt::format("{:06d}.png", t.index);
    if (!t.parts.empty()) WriteImage8(dir / "parts" / name, t.parts);
    if (!t.person_ids.empty()) WriteImage8(dir / "people" / name, t.person_ids);
    s.truth << CameraTruthToJson(t) << '\n';
    if (!s.truth) PERCEPT_THROW("{}: cannot write the camera ground truth", dir.string());
}

void RecordingWriter::WriteTrajectory(const std::string& relative_path, const Trajectory& traj) {
    PERCEPT_ENSURE(!closed_, "the recording {} is closed", dir_.string());
    const fs::path file = dir_ / relative_path;
    MakeDir(file.parent_path());
    WriteTrajectoryCsv(file, traj);
}

void RecordingWriter::WriteRobotPose(Stamp stamp_ns, const Isometry3d& T) {
    PERCEPT_ENSURE(!closed_, "the recording {} is closed", dir_.string());
    PERCEPT_ENSURE(T.matrix().allFinite(), "robot pose at {} ns is not finite", stamp_ns);
    if (!robot_.is_open()) {
        MakeDir(dir_ / "robot");
        robot_.open(dir_ / "robot" / "poses.csv", std::ios::trunc);
        robot_ << "stamp_ns,x,y,z,qx,qy,qz,qw\n";
    }
    const Eigen::Quaterniond q(T.linear());
    const Eigen::Vector3d t = T.translation();
    robot_ << fmt::format("{},{},{},{},{},{},{},{}\n", stamp_ns, t.x(), t.y(), t.z(), q.x(), q.y(),
                          q.z(), q.w());
    if (!robot_) PERCEPT_THROW("{}: cannot write the robot poses", dir_.string());
}

void RecordingWriter::WriteMap(const OccupancyGrid& map) {
    PERCEPT_ENSURE(!closed_, "the recording {} is closed", dir_.string());
    MakeDir(dir_ / "map");
    WriteOccupancyMap(dir_ / "map" / "map.yaml", map);
}

void RecordingWriter::Close() {
    if (closed_) return;
    closed_ = true;
    for (auto& s : streams_) {
        s->index.flush();
        if (!s->index) PERCEPT_THROW("{}: the index could not be written", s->dir.string());
        s->index.close();
        if (s->truth.is_open()) s->truth.close();
    }
    if (truth_.is_open()) truth_.close();
    if (robot_.is_open()) robot_.close();
}

}  // namespace percept::io
