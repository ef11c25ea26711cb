#include "percept/pipeline/Pipeline.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Log.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <tuple>
#include <map>
#include <mutex>
#include <thread>

namespace percept::pipeline {

NetworkInfo ColorOnly(const NetworkInfo& network) {
    NetworkInfo out = network;
    for (CameraInfo& c : out.cameras) {
        // A depth camera's color is registered to its depth (CameraNode requires it): the
        // depth intrinsics describe the same view, and ground-truth pixels are in them.
        if (c.depth) c.color = c.depth;
        c.has_color = c.color.has_value();
        c.has_depth = c.has_ir = false;
        c.depth.reset();
    }
    out.Validate();
    return out;
}

ColorOnlySource::ColorOnlySource(FrameSource& inner) : inner_(inner), network_(ColorOnly(inner.network())) {}

void ColorOnlySource::Load(Ticket& ticket, SourceFrame& out) const {
    inner_.Load(ticket, out);
    out.frame.depth = DepthImage();
    out.frame.ir = IrImage();
}

CameraSubsetSource::CameraSubsetSource(FrameSource& inner, const std::vector<std::string>& camera_ids, std::size_t frame_count)
    : inner_(inner), frame_count_(frame_count) {
    const auto& all = inner.network().cameras;
    network_.name = inner.network().name;
    to_subset_.assign(all.size(), -1);
    for (const std::string& id : camera_ids) {
        const auto it = std::find_if(all.begin(), all.end(), [&](const CameraInfo& c) { return c.id == id; });
        if (it == all.end()) PERCEPT_THROW("the network has no camera '{}'", id);
        const auto i = static_cast<std::size_t>(it - all.begin());
        if (to_subset_[i] >= 0) PERCEPT_THROW("camera '{}' is named twice", id);
        to_subset_[i] = static_cast<int>(to_inner_.size());
        to_inner_.push_back(i);
        network_.cameras.push_back(*it);
    }
}

std::optional<FrameSource::Ticket> CameraSubsetSource::Next() {
    while (auto t = inner_.Next()) {
        const int i = t->camera < to_subset_.size() ? to_subset_[t->camera] : -1;
        if (i < 0) continue;
        t->camera = static_cast<std::size_t>(i);
        return t;
    }
    return std::nullopt;
}

void CameraSubsetSource::Load(Ticket& ticket, SourceFrame& out) const {
    Ticket inner = std::move(ticket);
    inner.camera = to_inner_.at(inner.camera);
    inner_.Load(inner, out);
}

RecordingSource::RecordingSource(io::RecordingReader& reader) : reader_(reader) {
    for (const auto& cam : reader_.network().cameras)
        for (auto& t : reader_.ReadCameraTruth(cam.id)) truth_[cam.id][t.index] = std::move(t);
}

std::optional<FrameSource::Ticket> RecordingSource::Next() {
    auto f = reader_.Next();
    if (!f) return std::nullopt;
    Ticket t;
    const auto& cams = reader_.network().cameras;
    for (std::size_t i = 0; i < cams.size(); ++i)
        if (cams[i].id == f->camera_id) t.camera = i;
    t.index = f->index;
    SourceFrame sf;
    sf.frame = std::move(*f);
    const auto cam = truth_.find(sf.frame.camera_id);
    if (cam != truth_.end()) {
        const auto it = cam->second.find(sf.frame.index);
        if (it != cam->second.end()) sf.truth = it->second;
    }
    t.ready = std::move(sf);
    return t;
}

void RecordingSource::Load(Ticket& ticket, SourceFrame& out) const { out = std::move(*ticket.ready); }

namespace {

// A bounded blocking queue.
template <typename T>
class Queue {
public:
    explicit Queue(std::size_t capacity) : capacity_(capacity) {}
    void Push(T v) {
        std::unique_lock lock(m_);
        not_full_.wait(lock, [&] { return q_.size() < capacity_ || closed_; });
        q_.push_back(std::move(v));
        not_empty_.notify_one();
    }
    std::optional<T> Pop() {
        std::unique_lock lock(m_);
        not_empty_.wait(lock, [&] { return !q_.empty() || closed_; });
        if (q_.empty()) return std::nullopt;
        T v = std::move(q_.front());
        q_.pop_front();
        not_full_.notify_one();
        return v;
    }
    void Close() {
        std::lock_guard lock(m_);
        closed_ = true;
        not_empty_.notify_all();
        not_full_.notify_all();
    }

private:
    std::size_t capacity_;
    std::deque<T> q_;
    bool closed_ = false;
    std::mutex m_;
    std::condition_variable not_empty_, not_full_;
};

// Delivers outputs in the order they would reach the master with a per-camera result latency:
// outputs come in capture order; one that arrives at a = capture + latency can go once the
// captures have passed a (everything later arrives at or after its own capture).
class LatencyStage {
public:
    LatencyStage(const std::vector<Stamp>& latency_ns, const std::function<void(NodeOutput)>& sink)
        : latency_(latency_ns), sink_(sink) {
        for (Stamp l : latency_) delayed_ = delayed_ || l != 0;
    }
    void Push(NodeOutput out, std::size_t camera) {
        if (!delayed_) return sink_(std::move(out));
        const Stamp capture = out.stamp_ns;
        held_.emplace(capture + latency_[camera], std::move(out));
        Release(capture);
    }
    void Flush() { Release(std::numeric_limits<Stamp>::max()); }

private:
    void Release(Stamp now) {
        while (!held_.empty() && held_.begin()->first <= now) {
            sink_(std::move(held_.begin()->second));
            held_.erase(held_.begin());
        }
    }
    std::vector<Stamp> latency_;
    const std::function<void(NodeOutput)>& sink_;
    std::multimap<Stamp, NodeOutput> held_;
    bool delayed_ = false;
};

}  // namespace

RunStats RunPipeline(FrameSource& source, const PipelineConfig& config, Master& master, const RunHooks& hooks) {
    RunStats stats = RunNodes(source, config, [&](NodeOutput out) { master.Push(std::move(out)); }, hooks);
    master.Finish();
    master.SaveFaceGallery();
    stats.master = master.stats();
    return stats;
}

RunStats RunNodes(FrameSource& source, const PipelineConfig& config, const std::function<void(NodeOutput)>& sink,
                  const RunHooks& hooks) {
    const auto& progress = hooks.progress;
    const auto t0 = std::chrono::steady_clock::now();
    const auto& cams = source.network().cameras;
    PERCEPT_ENSURE(!cams.empty(), "the network has no camera");
    std::vector<CameraNode> nodes;
    nodes.reserve(cams.size());
    for (std::size_t i = 0; i < cams.size(); ++i) nodes.emplace_back(cams[i], config, i);
    const std::size_t total = source.FrameCount();
    RunStats stats;
    std::atomic<std::size_t> failed{0};
    std::vector<Stamp> latency(cams.size(), 0);
    if (config.estimator == "oracle")
        for (std::size_t i = 0; i < cams.size(); ++i)
            latency[i] = config.oracle.latency_ns + static_cast<Stamp>(i) * config.oracle.latency_step_ns;
    LatencyStage delay(latency, sink);  // used by one thread at a time (the caller or the master thread)
    // One frame through its node; a frame that throws is counted and logged, never fatal.
    auto process = [&](FrameSource::Ticket& ticket, CameraNode& node) -> std::optional<NodeOutput> {
        try {
            SourceFrame sf;
            source.Load(ticket, sf);
            if (hooks.on_frame) hooks.on_frame(sf);
            return node.Process(sf.frame, sf.truth ? &*sf.truth : nullptr);
        } catch (const std::exception& e) {
            ++failed;
            log::WarnLimited("pipeline-node-error", 10.0, "camera '{}': frame {} failed: {}", node.camera().id,
                             ticket.index, e.what());
            return std::nullopt;
        }
    };

    if (config.deterministic) {
        while (auto ticket = source.Next()) {
            if (auto out = process(*ticket, nodes[ticket->camera])) delay.Push(std::move(*out), ticket->camera);
            if (++stats.frames % 64 == 0 && progress) progress(stats.frames, total);
        }
    } else {
        std::vector<std::unique_ptr<Queue<FrameSource::Ticket>>> inputs;
        for (std::size_t i = 0; i < cams.size(); ++i)
            inputs.push_back(std::make_unique<Queue<FrameSource::Ticket>>(static_cast<std::size_t>(config.queue_depth)));
        // Outputs go to the sink in source order (a sequence number per frame), whatever the
        // speed of each node: a replay faster than real time gives the master exactly what the
        // deterministic mode gives it. The backlog is bounded: the source waits on full queues.
        Queue<std::tuple<std::size_t, std::size_t, std::optional<NodeOutput>>> outputs(cams.size() * static_cast<std::size_t>(config.queue_depth) * 2);
        std::vector<std::thread> workers;
        for (std::size_t i = 0; i < cams.size(); ++i)
            workers.emplace_back([&, i] {
                while (auto ticket = inputs[i]->Pop()) {
                    const std::size_t seq = ticket->seq;
                    outputs.Push({seq, i, process(*ticket, nodes[i])});
                }
            });
        // One exception barrier per thread: an exception in the sink (the master) is kept, the
        // remaining outputs are drained so the workers can finish, and it is rethrown after
        // every thread has been joined; so is one from the source on this thread.
        std::exception_ptr master_error;
        std::thread master_thread([&] {
            std::map<std::size_t, std::pair<std::size_t, std::optional<NodeOutput>>> pending;
            std::size_t next = 0;
            while (auto out = outputs.Pop()) {
                if (master_error) continue;  // draining
                try {
                    auto& [seq, cam, output] = *out;
                    pending.emplace(seq, std::make_pair(cam, std::move(output)));
                    for (auto it = pending.begin(); it != pending.end() && it->first == next;
                         it = pending.erase(it), ++next)
                        if (it->second.second) delay.Push(std::move(*it->second.second), it->second.first);
                } catch (...) {
                    master_error = std::current_exception();
                }
            }
        });
        std::exception_ptr source_error;
        try {
            std::size_t seq = 0;
            while (auto ticket = source.Next()) {
                const std::size_t cam = ticket->camera;
                ticket->seq = seq++;
                inputs[cam]->Push(std::move(*ticket));
                if (++stats.frames % 64 == 0 && progress) progress(stats.frames, total);
            }
        } catch (...) {
            source_error = std::current_exception();
        }
        for (auto& q : inputs) q->Close();
        for (auto& w : workers) w.join();
        outputs.Close();
        master_thread.join();
        if (source_error) std::rethrow_exception(source_error);
        if (master_error) std::rethrow_exception(master_error);
    }
    delay.Flush();
    stats.failed_frames = failed;
    stats.skipped_frames = source.SkippedFrames();
    if (progress) progress(stats.frames, total);  // frames the source delivered (total is its estimate)
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& n : nodes) stats.nodes.push_back(n.stats());
    return stats;
}

}  // namespace percept::pipeline
