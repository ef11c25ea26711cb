#pragma once
/// ROS 1 bags in: `percept recording import --rosbag FILE.bag` (docs/recording.md). Reads
/// sensor_msgs/Image depth (16UC1 mm, 32FC1 m) and color (rgb8, bgr8, rgba8, bgra8, mono8),
/// the sensor_msgs/CameraInfo beside each image topic, and /tf and /tf_static for the cameras'
/// poses, and writes a percept recording. Built with Debian's librosbag-storage-dev
/// (PERCEPT_WITH_ROSBAG); without it, ImportRosbag throws saying so.

#include "percept/core/Camera.hpp"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace percept::io {

struct RosbagImportOptions {
    /// The tf frame that is percept's world (z up, as REP 103 has it); when the bag has no such
    /// frame, the root of each camera's tf chain.
    std::string world_frame = "world";
    std::size_t max_frames = 0;      ///< per camera; 0: all
    double pair_tolerance_s = 0.02;  ///< a color image goes with the depth image this close in time
    bool overwrite = false;
    std::string color_extension = ".png";
};

struct RosbagImportStats {
    NetworkInfo network;
    std::vector<std::size_t> frames;  ///< per camera of `network`
    std::vector<std::string> notes;   ///< what was assumed or left out, for the user
    std::size_t messages = 0, images_unpaired = 0;
};

/// True when this build reads bags.
bool RosbagSupported();

/// Throws percept::Error naming the file and the problem: not a bag, no image topic, an
/// unsupported encoding, an image without its camera_info, a camera frame tf cannot reach.
RosbagImportStats ImportRosbag(const std::filesystem::path& bag, const std::filesystem::path& out,
                               const RosbagImportOptions& options = {});

}  // namespace percept::io
