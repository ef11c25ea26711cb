#pragma once
/// A stamped sequence of poses (a robot's T_world_base over time) with interpolation.

#include "percept/core/Time.hpp"
#include "percept/core/Transform.hpp"

#include <optional>
#include <vector>

namespace percept {

struct StampedPose {
    Stamp stamp_ns = 0;
    Isometry3d pose = Isometry3d::Identity();
};

class Trajectory {
public:
    /// Appends a pose. Precondition: stamps strictly increase (throws percept::Error otherwise).
    void Append(Stamp stamp_ns, const Isometry3d& pose);
    /// The pose at a stamp, interpolated between neighbours (linear + slerp); nullopt outside
    /// [front, back] by more than `max_extrapolation_ns` (then the nearest end pose is used).
    std::optional<Isometry3d> At(Stamp stamp_ns, Stamp max_extrapolation_ns = 0) const;

    const std::vector<StampedPose>& poses() const { return poses_; }
    bool empty() const { return poses_.empty(); }
    std::size_t size() const { return poses_.size(); }

private:
    std::vector<StampedPose> poses_;
};

}  // namespace percept
