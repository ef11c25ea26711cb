#pragma once
/// Ground truth of a recording (written by the simulator, or by annotation of real data).

#include "percept/core/Skeleton.hpp"
#include "percept/core/Time.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace percept {

/// One person at one instant, in the world frame.
struct PersonTruth {
    std::int64_t id = -1;  ///< identity, stable over the whole recording
    std::string name;
    Skeleton3D skeleton;  ///< world frame; joints out of the body model are invalid
    bool fallen = false;  ///< lying on the floor
};

/// Everyone in the scene at one stamp.
struct GroundTruthFrame {
    Stamp stamp_ns = 0;
    std::vector<PersonTruth> people;
};

}  // namespace percept
