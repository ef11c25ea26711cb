#include "percept/track/ReorderBuffer.hpp"

#include <algorithm>

namespace percept::track {

void ReorderBuffer::Push(NodeOutput out) {
    const auto last = last_by_camera_.find(out.camera_id);
    if (last != last_by_camera_.end() && out.stamp_ns == last->second) {
        ++duplicates_;  // the same frame again
        return;
    }
    if ((any_released_ && out.stamp_ns < released_) ||
        (last != last_by_camera_.end() && out.stamp_ns < last->second)) {
        ++late_;  // too old to be placed in order, or this camera went backwards
        return;
    }
    last_by_camera_[out.camera_id] = out.stamp_ns;
    newest_ = std::max(newest_, out.stamp_ns);
    held_.emplace(out.stamp_ns, std::move(out));
}

std::vector<NodeOutput> ReorderBuffer::PopReady() {
    std::vector<NodeOutput> ready;
    while (!held_.empty() && held_.begin()->first <= newest_ - window_ns_) {
        released_ = held_.begin()->first;
        any_released_ = true;
        ready.push_back(std::move(held_.begin()->second));
        held_.erase(held_.begin());
    }
    return ready;
}

std::vector<NodeOutput> ReorderBuffer::Flush() {
    std::vector<NodeOutput> all;
    for (auto& [stamp, out] : held_) {  // NOLINT(performance-for-range-copy)
        released_ = stamp;
        any_released_ = true;
        all.push_back(std::move(out));
    }
    held_.clear();
    return all;
}

}  // namespace percept::track
