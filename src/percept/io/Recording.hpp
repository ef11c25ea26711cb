#pragma once
/// The recording folder format (docs/recording.md): network.yaml, one folder per camera with
/// 16-bit PNG depth (in the camera's depth unit, millimetres by default), color and IR images and
/// an index of stamps, and optional groundtruth/, map/ and robot/.

#include "percept/core/Camera.hpp"
#include "percept/core/Frame.hpp"
#include "percept/core/GroundTruth.hpp"
#include "percept/core/OccupancyGrid.hpp"
#include "percept/core/Trajectory.hpp"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace percept::io {

struct RecordingWriterOptions {
    bool overwrite = false;           ///< allow writing into a folder that holds a recording
    std::string color_extension = ".png";  ///< ".png" (lossless) or ".jpg"
};

/// Writes a recording. Frames of each camera must come with increasing stamps. Every method
/// throws percept::Error on I/O failure or on a frame that contradicts the network description.
/// Write() and WriteCameraTruth() may be called concurrently for different cameras; the other
/// methods must not run concurrently with anything.
class RecordingWriter {
public:
    RecordingWriter(const std::filesystem::path& dir, NetworkInfo network,
                    RecordingWriterOptions options = {});
    ~RecordingWriter();
    RecordingWriter(const RecordingWriter&) = delete;
    RecordingWriter& operator=(const RecordingWriter&) = delete;

    /// Writes the frame's non-empty images and appends it to the camera's index.
    void Write(const Frame& frame);
    /// Appends one line to groundtruth/people.jsonl.
    void WriteGroundTruth(const GroundTruthFrame& truth);
    /// Appends one line to groundtruth/<camera>/truth.jsonl and writes its non-empty label
    /// images (groundtruth/<camera>/parts/, people/).
    void WriteCameraTruth(const std::string& camera_id, const CameraTruthFrame& truth);
    /// Writes a trajectory to a CSV file inside the recording (e.g. groundtruth/robot.csv).
    void WriteTrajectory(const std::string& relative_path, const Trajectory& trajectory);
    /// Appends a robot pose (T_world_base) to robot/poses.csv.
    void WriteRobotPose(Stamp stamp_ns, const Isometry3d& T_world_base);
    /// Writes map/map.yaml and map/map.pgm.
    void WriteMap(const OccupancyGrid& map);
    /// Flushes and closes every file; further writes throw. Called by the destructor.
    void Close();

    const NetworkInfo& network() const { return network_; }
    std::size_t frames_written() const { return frames_written_.load(); }

private:
    struct CameraStream;
    CameraStream& StreamFor(const std::string& camera_id);

    std::filesystem::path dir_;
    NetworkInfo network_;
    RecordingWriterOptions options_;
    std::vector<std::unique_ptr<CameraStream>> streams_;
    std::ofstream truth_;
    std::ofstream robot_;
    Stamp last_truth_ns_ = 0;
    std::atomic<std::size_t> frames_written_{0};
    bool closed_ = false;
};

struct RecordingReaderOptions {
    bool load_depth = true;
    bool load_color = true;
    bool load_ir = true;
    std::vector<std::string> cameras;  ///< only these cameras; empty: all
    /// false: a missing or corrupt image throws. true: that frame is skipped and counted
    /// (skipped_frames()) with a rate-limited warning.
    bool skip_unreadable = false;
};

/// One entry of a camera's index.
struct IndexEntry {
    std::int64_t index = 0;
    Stamp stamp_ns = 0;
    std::string depth, color, ir;  ///< file names relative to the camera folder; empty: none
};

/// Reads a recording frame by frame, in stamp order across cameras, loading only the images of
/// the frame asked for. The constructor reads network.yaml, the indices and the robot poses and
/// throws percept::Error (naming the file, line and field) when any of them is malformed.
class RecordingReader {
public:
    explicit RecordingReader(const std::filesystem::path& dir, RecordingReaderOptions options = {});

    const NetworkInfo& network() const { return network_; }
    const std::filesystem::path& dir() const { return dir_; }

    /// The next frame in stamp order (ties: network order), or nullopt at the end.
    std::optional<Frame> Next();
    /// Starts again from the first frame.
    void Rewind();
    /// Moves past every frame stamped before `stamp_ns` without loading it (a node that joins
    /// a replay late); returns how many frames it passed.
    std::size_t SkipUntil(Stamp stamp_ns);

    std::size_t FrameCount() const;
    std::size_t FrameCount(const std::string& camera_id) const;
    /// First and last stamps over all selected cameras (0 when there are no frames).
    Stamp FirstStamp() const { return StampRange().first; }
    Stamp LastStamp() const { return StampRange().second; }
    std::pair<Stamp, Stamp> StampRange() const;
    const std::vector<IndexEntry>& Index(const std::string& camera_id) const;
    std::size_t skipped_frames() const { return skipped_; }

    bool HasGroundTruth() const;
    /// Reads groundtruth/people.jsonl whole (small: joints only). Throws if malformed.
    std::vector<GroundTruthFrame> ReadGroundTruth() const;
    /// Per-camera ground truth (groundtruth/<camera>/truth.jsonl), without the label images;
    /// empty when the recording has none for this camera.
    std::vector<CameraTruthFrame> ReadCameraTruth(const std::string& camera_id) const;
    /// The label images of one frame (parts, person ids); throws if absent.
    CameraTruthFrame ReadCameraLabels(const std::string& camera_id, std::int64_t index) const;
    bool HasMap() const;
    OccupancyGrid ReadMap() const;
    /// Robot poses (empty when the recording has none).
    const Trajectory& robot_trajectory() const { return robot_; }

private:
    struct CameraCursor {
        std::shared_ptr<const CameraInfo> info;
        std::vector<IndexEntry> entries;
        std::size_t next = 0;
    };
    std::optional<Frame> Load(const CameraCursor& cam, const IndexEntry& entry);

    std::filesystem::path dir_;
    RecordingReaderOptions options_;
    NetworkInfo network_;
    std::vector<CameraCursor> cameras_;
    Trajectory robot_;
    std::size_t skipped_ = 0;
};

/// Ground truth lines (groundtruth/people.jsonl) to and from JSON text, one frame per line.
std::string GroundTruthToJson(const GroundTruthFrame& truth);
GroundTruthFrame GroundTruthFromJson(const std::string& line, const std::string& where);

std::string CameraTruthToJson(const CameraTruthFrame& truth);
CameraTruthFrame CameraTruthFromJson(const std::string& line, const std::string& where);

/// Robot trajectory files (stamp_ns,x,y,z,qx,qy,qz,qw).
Trajectory ReadTrajectoryCsv(const std::filesystem::path& file);
void WriteTrajectoryCsv(const std::filesystem::path& file, const Trajectory& trajectory);

}  // namespace percept::io
