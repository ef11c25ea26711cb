#pragma once
/// Ground truth of a recording (written by the simulator, or by annotation of real data).

#include "percept/core/Image.hpp"
#include "percept/core/Skeleton.hpp"
#include "percept/core/Time.hpp"

#include <array>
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
    /// Where the person is on the floor (x, y; z = 0), e.g. where a fallen person lies.
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

/// Everyone in the scene at one stamp.
struct GroundTruthFrame {
    Stamp stamp_ns = 0;
    std::vector<PersonTruth> people;
};

/// Where a joint appears in one camera's image.
struct JointProjection {
    enum State : std::uint8_t { kOutside = 0, kOccluded = 1, kVisible = 2 };
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
    double depth_m = 0;         ///< along the optical axis
    State state = kOutside;     ///< outside the image (or behind the camera), hidden, or seen
};

/// One person as one camera saw them in one frame.
struct PersonProjection {
    std::int64_t id = -1;
    std::array<JointProjection, kNumJoints> joints{};
    std::array<int, 4> bbox{-1, -1, -1, -1};  ///< x0, y0, x1, y1 of the visible pixels (-1: none)
    int pixels = 0;                           ///< visible pixels
    bool fallen = false;
};

/// Per-camera ground truth of one frame: 2D joints, and label images when the recording has
/// them (body parts, and person index + 1; 0 means none).
struct CameraTruthFrame {
    std::int64_t index = 0;
    Stamp stamp_ns = 0;  ///< the frame's stamp (camera clock)
    Stamp true_ns = 0;   ///< the true capture time (simulation clock)
    std::vector<PersonProjection> people;
    LabelImage parts;
    LabelImage person_ids;
};

}  // namespace percept
