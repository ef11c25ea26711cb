#pragma once
/// The robot-side chain on a stream of depth frames (seed thesis Sec. 6.2): the single-view
/// detector, map verification of each detection through the robot's pose, and the multi-view
/// validator, validated every period_s of the frames' own clock (the first validation one
/// period after the first frame). Deterministic: used for recordings and simulated patrols;
/// on a live robot ValidatorThread validates on the wall clock instead.
#include "percept/fall/FallDetector.hpp"
#include "percept/fall/MapVerifier.hpp"
#include "percept/fall/MultiViewValidator.hpp"

#include <optional>

namespace percept::fall {

class FallPipeline {
public:
    /// Without a map every detection goes to the validator. Throws percept::Error for invalid
    /// validator settings.
    FallPipeline(FallDetector detector, std::optional<MapVerifier> map, ValidatorConfig validator = {});

    struct Step {
        FallResult result;
        std::size_t detections = 0, map_rejected = 0;  ///< this frame's
        std::vector<ConfirmedFall> confirmed;          ///< by the validations due before this frame
        double detect_ms = 0;                          ///< wall time of the single-view detector
    };
    /// One frame: `T_floor_cam` is the detector's frame (the robot's base, or the world),
    /// `T_map_floor` takes its detections into the map. Validations due at or before `stamp`
    /// run first. A frame older than the last one is processed; it does not move the clock back.
    Step Process(const PointCloud& cloud, const Isometry3d& T_floor_cam, const Isometry3d& T_map_floor, Stamp stamp);
    /// The last validation (at the later of the last frame and the next due time); returns the
    /// falls it confirms.
    std::vector<ConfirmedFall> Finish();

    const MultiViewValidator& validator() const { return validator_; }
    std::size_t frames() const { return frames_; }
    std::size_t detections() const { return detections_; }
    std::size_t map_rejected() const { return map_rejected_; }

private:
    FallDetector detector_;
    std::optional<MapVerifier> map_;
    MultiViewValidator validator_;
    Stamp next_ = 0, last_ = 0;
    bool started_ = false;
    std::size_t frames_ = 0, detections_ = 0, map_rejected_ = 0;
};

}  // namespace percept::fall
