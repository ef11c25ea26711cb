#pragma once
/// The master's input order: skeletons from asynchronous cameras, held briefly and released in
/// stamp order, so that the trackers never apply an input backwards.

#include "percept/core/Time.hpp"
#include "percept/core/Track.hpp"

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace percept::track {

/// Orders inputs from asynchronous cameras: holds each for `window_s` and releases them in stamp
/// order; an input older than one already released is late, dropped and counted; an exact
/// duplicate (same camera and stamp) is dropped and counted.
class ReorderBuffer {
public:
    explicit ReorderBuffer(double window_s = 0.1) : window_ns_(static_cast<Stamp>(window_s * 1e9)) {}
    void Push(NodeOutput out);
    /// Outputs whose stamp is at least `window_s` older than the newest pushed, in stamp order.
    std::vector<NodeOutput> PopReady();
    /// Everything still held, in stamp order (at the end of a run).
    std::vector<NodeOutput> Flush();
    std::size_t late() const { return late_; }
    std::size_t duplicates() const { return duplicates_; }

private:
    Stamp window_ns_;
    std::multimap<Stamp, NodeOutput> held_;
    Stamp newest_ = 0, released_ = 0;
    bool any_released_ = false;
    std::map<std::string, Stamp> last_by_camera_;  // newest stamp accepted per camera
    std::size_t late_ = 0, duplicates_ = 0;
};

}  // namespace percept::track
