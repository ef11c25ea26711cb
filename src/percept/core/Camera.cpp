#include "percept/core/Camera.hpp"

#include "percept/core/Error.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

namespace percept {

void CameraInfo::Validate() const {
    const bool id_ok = !id.empty() && std::all_of(id.begin(), id.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    PERCEPT_ENSURE(id_ok, "camera id '{}' must be non-empty and use only letters, digits, _ and -",
                   id);
    PERCEPT_ENSURE(has_depth || has_color || has_ir, "camera '{}' has no stream", id);
    PERCEPT_ENSURE(!(has_depth || has_ir) || depth.has_value(),
                   "camera '{}' has a depth or IR stream but no depth intrinsics", id);
    PERCEPT_ENSURE(!has_color || color.has_value(),
                   "camera '{}' has a color stream but no color intrinsics", id);
    PERCEPT_ENSURE(std::isfinite(rate_hz) && rate_hz > 0, "camera '{}': rate_hz must be > 0, got {}",
                   id, rate_hz);
    PERCEPT_ENSURE(std::isfinite(depth_unit_m) && depth_unit_m > 0,
                   "camera '{}': depth_unit_m must be > 0, got {}", id, depth_unit_m);
    // A camera network spans a building, a robot's a map: 100 km is far beyond either.
    for (const auto* T : {&T_world_cam, &T_cam_color}) {
        const Eigen::Vector3d t = T->translation();
        PERCEPT_ENSURE(t.allFinite() && t.cwiseAbs().maxCoeff() <= kMaxTranslationM,
                       "camera '{}': a translation of ({}, {}, {}) m is outside +-{} m", id, t.x(), t.y(), t.z(),
                       kMaxTranslationM);
    }
}

const CameraInfo* NetworkInfo::Find(const std::string& camera_id) const {
    for (const CameraInfo& c : cameras) {
        if (c.id == camera_id) return &c;
    }
    return nullptr;
}

void NetworkInfo::Validate() const {
    std::set<std::string> ids;
    for (const CameraInfo& c : cameras) {
        c.Validate();
        PERCEPT_ENSURE(ids.insert(c.id).second, "camera id '{}' appears twice", c.id);
    }
}

}  // namespace percept
