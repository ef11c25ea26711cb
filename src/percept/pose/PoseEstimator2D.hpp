#pragma once
/// The 2D body-pose estimator interface: one image in, every person found out, on the COCO-17
/// joint model (plus the chest, derived from the shoulders), in the image's pixel coordinates.

#include "percept/core/Image.hpp"
#include "percept/core/Skeleton.hpp"

#include <string>
#include <vector>

namespace percept::pose {

class PoseEstimator2D {
public:
    virtual ~PoseEstimator2D() = default;
    /// All people in an 8-bit RGB image, strongest first. Joints below the estimator's keypoint
    /// threshold are present with their score but valid == false.
    virtual std::vector<Skeleton2D> Estimate(const ColorImage& rgb) = 0;
    /// "posenet", "openpose", "oracle".
    virtual std::string Name() const = 0;
};

}  // namespace percept::pose
