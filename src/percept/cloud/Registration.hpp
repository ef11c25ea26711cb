#pragma once
/// Depth-to-color registration for sensors whose color camera is separate: each depth point gets
/// the color of the pixel it reprojects to, unless another point is in front of it there
/// (occlusion check), in which case it gets none.

#include "percept/core/Image.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/PointCloud.hpp"
#include "percept/core/Transform.hpp"

#include <cstddef>
#include <vector>

namespace percept::cloud {

struct RegistrationConfig {
    /// A point farther than the nearest one in its color cell by more than this is occluded.
    double occlusion_tolerance_m = 0.03;
};

struct RegistrationStats {
    std::size_t colored = 0;
    std::size_t occluded = 0;     ///< behind another point as the color camera sees them
    std::size_t outside = 0;      ///< outside the color image
};

class ColorRegistration {
public:
    /// `T_color_depth` maps points in the depth camera's frame into the color camera's frame.
    ColorRegistration(const Intrinsics& depth_k, const Intrinsics& color_k, const Isometry3d& T_color_depth,
                      const RegistrationConfig& config = {});
    /// Colors the points of `cloud` (depth camera frame, organized as the depth image) from
    /// `color` into a color image registered to the depth image (`registered`, depth size;
    /// black where there is no color). Throws percept::Error on size mismatches.
    RegistrationStats Register(const PointCloud& cloud, const ColorImage& color, ColorImage& registered);

private:
    Intrinsics depth_k_, color_k_;
    Eigen::Matrix3f R_;
    Eigen::Vector3f t_;
    RegistrationConfig config_;
    int cell_ = 1;                 // z-buffer cell size in color pixels (about one depth pixel)
    std::vector<float> zbuf_;
    std::vector<int> target_;      // color pixel of each point, -1: none
    std::vector<float> zc_;        // depth of each point in the color camera
};

}  // namespace percept::cloud
