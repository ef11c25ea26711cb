#pragma once
// The frames of one camera of a recording that a command works on: one frame (by number, or
// the first) or all of them.

#include "percept/core/Error.hpp"
#include "percept/io/Recording.hpp"

#include <functional>
#include <string>

namespace percept::apps {

/// Calls `fn` with frame `index` of `camera` (the first when index < 0), or with every frame
/// of it when `all`. Throws percept::Error when there is no such frame.
inline void ForCameraFrames(io::RecordingReader& reader, const std::string& camera, long long index, bool all,
                            const std::function<void(const Frame&)>& fn) {
    int done = 0;
    while (auto f = reader.Next()) {
        if (f->camera_id != camera) continue;
        if (!all && index >= 0 && f->index != index) continue;
        fn(*f);
        ++done;
        if (!all) break;
    }
    if (done == 0) PERCEPT_THROW("{}: camera '{}' has no frame {}", reader.dir().string(), camera, index);
}

}  // namespace percept::apps
