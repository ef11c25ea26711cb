#pragma once
/// One camera frame: the images of one capture and where the camera was.

#include "percept/core/Camera.hpp"
#include "percept/core/Image.hpp"
#include "percept/core/Time.hpp"

#include <cstdint>
#include <memory>
#include <string>

namespace percept {

struct Frame {
    std::shared_ptr<const CameraInfo> camera;  ///< intrinsics, streams; never null in a valid frame
    std::string camera_id;
    Stamp stamp_ns = 0;
    std::int64_t index = 0;  ///< the camera's frame number
    DepthImage depth;        ///< empty when not captured or not loaded
    ColorImage color;        ///< RGB
    IrImage ir;
    /// The camera's pose in the world at stamp_ns (for robot-mounted cameras, the robot pose
    /// composed with T_base_cam).
    Isometry3d T_world_cam = Isometry3d::Identity();
};

}  // namespace percept
