#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/OccupancyMapIo.hpp"
#include "percept/io/Recording.hpp"
#include "percept/io/internal/Csv.hpp"

#include <limits>

namespace percept::io {

namespace fs = std::filesystem;

namespace {

constexpr Stamp kMaxPoseExtrapolationNs = 100'000'000;  // 0.1 s

std::vector<IndexEntry> ReadIndex(const fs::path& file, const CameraInfo& cam) {
    internal::CsvReader csv(file, {"index", "stamp_ns", "depth", "color", "ir"});
    std::vector<IndexEntry> entries;
    std::vector<std::string> f;
    while (csv.Next(f)) {
        IndexEntry e;
        e.index = csv.ParseInt(f[0], "index");
        e.stamp_ns = csv.ParseInt(f[1], "stamp_ns");
        e.depth = f[2];
        e.color = f[3];
        e.ir = f[4];
        if (!e.depth.empty() && !cam.has_depth) csv.Fail("a depth file, but the camera has no depth stream");
        if (!e.color.empty() && !cam.has_color) csv.Fail("a color file, but the camera has no color stream");
        if (!e.ir.empty() && !cam.has_ir) csv.Fail("an IR file, but the camera has no IR stream");
        for (const std::string* name : {&e.depth, &e.color, &e.ir}) {
            if (name->find("..") != std::string::npos || (!name->empty() && (*name)[0] == '/')) {
                csv.Fail(fmt::format("file name '{}' must stay inside the camera folder", *name));
            }
        }
        if (!entries.empty() && e.index <= entries.back().index) {
            csv.Fail(fmt::format("frame number {} does not increase (previous {})", e.index,
                                 entries.back().index));
        }
        entries.push_back(std::move(e));
    }
    return entries;
}

}  // namespace

Trajectory ReadTrajectoryCsv(const fs::path& file) {
    internal::CsvReader csv(file, {"stamp_ns", "x", "y", "z", "qx", "qy", "qz", "qw"});
    Trajectory trajectory;
    std::vector<std::string> f;
    while (csv.Next(f)) {
        const Stamp t = csv.ParseInt(f[0], "stamp_ns");
        const Eigen::Vector3d p(csv.ParseDouble(f[1], "x"), csv.ParseDouble(f[2], "y"),
                                csv.ParseDouble(f[3], "z"));
        const Eigen::Quaterniond q(csv.ParseDouble(f[7], "qw"), csv.ParseDouble(f[4], "qx"),
                                   csv.ParseDouble(f[5], "qy"), csv.ParseDouble(f[6], "qz"));
        if (std::abs(q.norm() - 1.0) > 1e-3) csv.Fail("the quaternion is not of unit length");
        if (!trajectory.empty() && t <= trajectory.poses().back().stamp_ns) {
            csv.Fail("stamps must increase");
        }
        trajectory.Append(t, MakeTransform(p, q));
    }
    return trajectory;
}

void WriteTrajectoryCsv(const fs::path& file, const Trajectory& trajectory) {
    std::ofstream out(file, std::ios::trunc);
    out << "stamp_ns,x,y,z,qx,qy,qz,qw\n";
    for (const StampedPose& p : trajectory.poses()) {
        const Eigen::Quaterniond q(p.pose.linear());
        const Eigen::Vector3d t = p.pose.translation();
        out << fmt::format("{},{},{},{},{},{},{},{}\n", p.stamp_ns, t.x(), t.y(), t.z(), q.x(),
                           q.y(), q.z(), q.w());
    }
    if (!out) PERCEPT_THROW("{}: cannot write the trajectory", file.string());
}

RecordingReader::RecordingReader(const fs::path& dir, RecordingReaderOptions options)
    : dir_(dir), options_(std::move(options)) {
    if (!fs::is_directory(dir_)) PERCEPT_THROW("{}: no such recording folder", dir_.string());
    const fs::path net = dir_ / "network.yaml";
    if (!fs::exists(net)) {
        PERCEPT_THROW("{}: not a recording (no network.yaml; see docs/recording.md)",
                      dir_.string());
    }
    network_ = ReadNetworkYaml(net);
    for (const std::string& id : options_.cameras) {
        if (!network_.Find(id)) {
            PERCEPT_THROW("{}: the recording has no camera '{}'", dir_.string(), id);
        }
    }
    bool any_robot = false;
    for (const CameraInfo& cam : network_.cameras) {
        if (!options_.cameras.empty() &&
            std::find(options_.cameras.begin(), options_.cameras.end(), cam.id) ==
                options_.cameras.end()) {
            continue;
        }
        CameraCursor cursor;
        cursor.info = std::make_shared<const CameraInfo>(cam);
        const fs::path index = dir_ / cam.id / "index.csv";
        if (!fs::exists(index)) PERCEPT_THROW("{}: missing (camera '{}')", index.string(), cam.id);
        cursor.entries = ReadIndex(index, cam);
        any_robot = any_robot || cam.mount == Mount::kRobot;
        cameras_.push_back(std::move(cursor));
    }
    const fs::path poses = dir_ / "robot" / "poses.csv";
    if (fs::exists(poses)) robot_ = ReadTrajectoryCsv(poses);
    if (any_robot && robot_.empty()) {
        PERCEPT_THROW("{}: a camera is mounted on a robot but robot/poses.csv is missing or empty",
                      dir_.string());
    }
}

void RecordingReader::Rewind() {
    for (CameraCursor& c : cameras_) c.next = 0;
    skipped_ = 0;
}

std::optional<Frame> RecordingReader::Next() {
    while (true) {
        CameraCursor* best = nullptr;
        for (CameraCursor& c : cameras_) {
            if (c.next >= c.entries.size()) continue;
            if (!best || c.entries[c.next].stamp_ns < best->entries[best->next].stamp_ns) best = &c;
        }
        if (!best) return std::nullopt;
        const IndexEntry& entry = best->entries[best->next++];
        if (auto frame = Load(*best, entry)) return frame;
    }
}

std::size_t RecordingReader::SkipUntil(Stamp stamp_ns) {
    std::size_t n = 0;
    for (CameraCursor& c : cameras_) {
        while (c.next < c.entries.size() && c.entries[c.next].stamp_ns < stamp_ns) ++c.next, ++n;
    }
    return n;
}

std::optional<Frame> RecordingReader::Load(const CameraCursor& cam, const IndexEntry& e) {
    const CameraInfo& info = *cam.info;
    const fs::path cdir = dir_ / info.id;
    Frame f;
    f.camera = cam.info;
    f.camera_id = info.id;
    f.stamp_ns = e.stamp_ns;
    f.index = e.index;
    try {
        if (info.mount == Mount::kFixed) {
            f.T_world_cam = info.T_world_cam;
        } else {
            const auto base = robot_.At(e.stamp_ns, kMaxPoseExtrapolationNs);
            if (!base) {
                PERCEPT_THROW("{}: no robot pose near {} ns for camera '{}' frame {}",
                              dir_.string(), e.stamp_ns, info.id, e.index);
            }
            f.T_world_cam = *base * info.T_world_cam;
        }
        if (options_.load_depth && !e.depth.empty()) {
            f.depth = ReadImage16(cdir / e.depth, {info.depth->width(), info.depth->height()});
        }
        if (options_.load_color && !e.color.empty()) {
            f.color = ReadColor(cdir / e.color, {info.color->width(), info.color->height()});
        }
        if (options_.load_ir && !e.ir.empty()) {
            f.ir = ReadImage16(cdir / e.ir, {info.depth->width(), info.depth->height()});
        }
    } catch (const Error& err) {
        if (!options_.skip_unreadable) throw;
        ++skipped_;
        log::WarnLimited("recording-unreadable:" + dir_.string(), 5.0, "skipped a frame: {}",
                         err.what());
        return std::nullopt;
    }
    return f;
}

std::size_t RecordingReader::FrameCount() const {
    std::size_t n = 0;
    for (const CameraCursor& c : cameras_) n += c.entries.size();
    return n;
}

std::size_t RecordingReader::FrameCount(const std::string& camera_id) const {
    return Index(camera_id).size();
}

const std::vector<IndexEntry>& RecordingReader::Index(const std::string& camera_id) const {
    for (const CameraCursor& c : cameras_) {
        if (c.info->id == camera_id) return c.entries;
    }
    PERCEPT_THROW("{}: no camera '{}' among those read", dir_.string(), camera_id);
}

std::pair<Stamp, Stamp> RecordingReader::StampRange() const {
    Stamp lo = std::numeric_limits<Stamp>::max(), hi = std::numeric_limits<Stamp>::min();
    for (const CameraCursor& c : cameras_) {
        for (const IndexEntry& e : c.entries) {
            lo = std::min(lo, e.stamp_ns);
            hi = std::max(hi, e.stamp_ns);
        }
    }
    return lo > hi ? std::pair<Stamp, Stamp>{0, 0} : std::pair<Stamp, Stamp>{lo, hi};
}

bool RecordingReader::HasGroundTruth() const {
    return fs::exists(dir_ / "groundtruth" / "people.jsonl");
}

std::vector<GroundTruthFrame> RecordingReader::ReadGroundTruth() const {
    const fs::path file = dir_ / "groundtruth" / "people.jsonl";
    std::ifstream in(file);
    if (!in) PERCEPT_THROW("{}: cannot open the ground truth", file.string());
    std::vector<GroundTruthFrame> frames;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty()) continue;
        frames.push_back(GroundTruthFromJson(line, fmt::format("{}:{}", file.string(), n)));
        if (frames.size() > 1 && frames.back().stamp_ns <= frames[frames.size() - 2].stamp_ns) {
            PERCEPT_THROW("{}:{}: ground truth stamps must increase", file.string(), n);
        }
    }
    return frames;
}

std::vector<CameraTruthFrame> RecordingReader::ReadCameraTruth(const std::string& camera_id) const {
    const fs::path file = dir_ / "groundtruth" / camera_id / "truth.jsonl";
    std::vector<CameraTruthFrame> frames;
    if (!fs::exists(file)) return frames;
    std::ifstream in(file);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty()) continue;
        frames.push_back(CameraTruthFromJson(line, fmt::format("{}:{}", file.string(), n)));
    }
    return frames;
}

CameraTruthFrame RecordingReader::ReadCameraLabels(const std::string& camera_id,
                                                   std::int64_t index) const {
    const fs::path dir = dir_ / "groundtruth" / camera_id;
    const std::string name = fmt::format("{:06d}.png", index);
    CameraTruthFrame t;
    t.index = index;
    t.parts = ReadImage8(dir / "parts" / name);
    t.person_ids = ReadImage8(dir / "people" / name);
    return t;
}

bool RecordingReader::HasMap() const { return fs::exists(dir_ / "map" / "map.yaml"); }

OccupancyGrid RecordingReader::ReadMap() const {
    return ReadOccupancyMap(dir_ / "map" / "map.yaml");
}

}  // namespace percept::io
