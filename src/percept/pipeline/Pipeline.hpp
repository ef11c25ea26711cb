#pragma once
/// The main job in one process: a frame source (a recording, or the simulator through
/// eval::SimSource), one thread per camera node with a bounded queue, and the master on its own
/// thread; or, in deterministic mode, everything in order on the calling thread.

#include "percept/core/Frame.hpp"
#include "percept/core/GroundTruth.hpp"
#include "percept/io/Recording.hpp"
#include "percept/pipeline/CameraNode.hpp"
#include "percept/pipeline/Master.hpp"

#include <functional>
#include <map>
#include <memory>
#include <optional>

namespace percept::pipeline {

/// A frame with its ground truth when the source has it.
struct SourceFrame {
    Frame frame;
    std::optional<CameraTruthFrame> truth;
};

/// Frames in capture order. Next() runs on the calling thread; Load() may run on the camera's
/// worker thread (it must be thread-safe across cameras) and does the heavy part.
class FrameSource {
public:
    struct Ticket {
        std::size_t camera = 0;  ///< index into network().cameras
        std::int64_t index = 0;
        double t_s = 0;
        std::size_t seq = 0;  ///< position in the source (set by RunNodes)
        std::optional<SourceFrame> ready;  ///< when Next() already produced the frame
    };
    virtual ~FrameSource() = default;
    virtual const NetworkInfo& network() const = 0;
    virtual std::optional<Ticket> Next() = 0;
    virtual void Load(Ticket& ticket, SourceFrame& out) const = 0;
    virtual std::size_t FrameCount() const = 0;
    /// Frames the source could not read and skipped (a missing or corrupt image).
    virtual std::size_t SkippedFrames() const { return 0; }
};

/// Another source seen as RGB-only cameras: every camera's depth and IR are dropped, and a depth
/// camera's color intrinsics become its depth intrinsics (its color is registered to the depth,
/// as CameraNode requires; ground-truth pixels are the depth image's, and a CNN's joints are
/// scaled to them). The nodes then send 2D skeletons and the master
/// triangulates them: the RGB-only path run on RGB-D data (`percept eval --rgb-only`).
class ColorOnlySource final : public FrameSource {
public:
    explicit ColorOnlySource(FrameSource& inner);
    const NetworkInfo& network() const override { return network_; }
    std::optional<Ticket> Next() override { return inner_.Next(); }
    void Load(Ticket& ticket, SourceFrame& out) const override;
    std::size_t FrameCount() const override { return inner_.FrameCount(); }
    std::size_t SkippedFrames() const override { return inner_.SkippedFrames(); }

private:
    FrameSource& inner_;
    NetworkInfo network_;
};
/// The network as ColorOnlySource presents it.
NetworkInfo ColorOnly(const NetworkInfo& network);

/// Another source restricted to some of its cameras (in the order given): a node of a camera
/// network that runs only its own cameras. Frames of the other cameras are passed over
/// without being loaded. `frame_count` is the subset's frame count (the caller knows it).
class CameraSubsetSource final : public FrameSource {
public:
    /// Throws percept::Error naming an id that `inner` does not have.
    CameraSubsetSource(FrameSource& inner, const std::vector<std::string>& camera_ids, std::size_t frame_count);
    const NetworkInfo& network() const override { return network_; }
    std::optional<Ticket> Next() override;
    void Load(Ticket& ticket, SourceFrame& out) const override;
    std::size_t FrameCount() const override { return frame_count_; }
    std::size_t SkippedFrames() const override { return inner_.SkippedFrames(); }

private:
    FrameSource& inner_;
    NetworkInfo network_;
    std::vector<int> to_subset_;          // inner camera index -> subset index (-1: not in it)
    std::vector<std::size_t> to_inner_;   // subset index -> inner camera index
    std::size_t frame_count_;
};

/// A recording as a source, with its per-camera ground truth when present.
class RecordingSource final : public FrameSource {
public:
    explicit RecordingSource(io::RecordingReader& reader);
    const NetworkInfo& network() const override { return reader_.network(); }
    std::optional<Ticket> Next() override;
    void Load(Ticket& ticket, SourceFrame& out) const override;
    std::size_t FrameCount() const override { return reader_.FrameCount(); }
    std::size_t SkippedFrames() const override { return reader_.skipped_frames(); }

private:
    io::RecordingReader& reader_;
    std::map<std::string, std::map<std::int64_t, CameraTruthFrame>> truth_;  // camera -> index -> truth
};

struct RunStats {
    std::size_t frames = 0;         ///< frames the source delivered to the nodes
    std::size_t failed_frames = 0;  ///< frames whose node threw (logged, rate-limited)
    std::size_t skipped_frames = 0; ///< frames the source could not read (a missing or corrupt image)
    double seconds = 0;
    std::vector<NodeStats> nodes;  ///< per camera, network order
    MasterStats master;
};

struct RunHooks {
    /// Called now and then on the calling thread.
    std::function<void(std::size_t done, std::size_t total)> progress;
    /// Called with each frame as loaded, on its camera's thread (e.g. to keep ground truth).
    std::function<void(const SourceFrame&)> on_frame;
};

/// Runs every frame of `source` through the camera nodes; each NodeOutput goes to `sink`, from
/// one thread at a time (the master thread, or the caller in deterministic mode), in source
/// order in both modes (so both give the master the same sequence). Throws
/// percept::Error when a node cannot be built (see CameraNode); a frame that fails is counted
/// and logged, not thrown.
RunStats RunNodes(FrameSource& source, const PipelineConfig& config, const std::function<void(NodeOutput)>& sink,
                  const RunHooks& hooks = {});

/// RunNodes into `master`, then Master::Finish().
RunStats RunPipeline(FrameSource& source, const PipelineConfig& config, Master& master, const RunHooks& hooks = {});

}  // namespace percept::pipeline
