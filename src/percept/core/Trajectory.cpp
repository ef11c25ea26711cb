#include "percept/core/Trajectory.hpp"

#include "percept/core/Error.hpp"

#include <algorithm>

namespace percept {

void Trajectory::Append(Stamp stamp_ns, const Isometry3d& pose) {
    PERCEPT_ENSURE(poses_.empty() || stamp_ns > poses_.back().stamp_ns,
                   "trajectory stamps must increase: {} after {}", stamp_ns,
                   poses_.empty() ? 0 : poses_.back().stamp_ns);
    poses_.push_back({stamp_ns, pose});
}

std::optional<Isometry3d> Trajectory::At(Stamp t, Stamp max_extrapolation_ns) const {
    if (poses_.empty()) return std::nullopt;
    if (t <= poses_.front().stamp_ns) {
        if (poses_.front().stamp_ns - t > max_extrapolation_ns) return std::nullopt;
        return poses_.front().pose;
    }
    if (t >= poses_.back().stamp_ns) {
        if (t - poses_.back().stamp_ns > max_extrapolation_ns) return std::nullopt;
        return poses_.back().pose;
    }
    const auto after = std::upper_bound(poses_.begin(), poses_.end(), t,
                                        [](Stamp s, const StampedPose& p) { return s < p.stamp_ns; });
    const auto before = after - 1;
    const double s = static_cast<double>(t - before->stamp_ns) /
                     static_cast<double>(after->stamp_ns - before->stamp_ns);
    return Interpolate(before->pose, after->pose, s);
}

}  // namespace percept
