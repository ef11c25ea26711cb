#pragma once
// Bags for the importer's tests, written with Debian's rosbag library. Compiled as C++17 (ROS 1's
// message headers are not C++20), so this header holds only standard types.
#include <string>

namespace percept::test {

struct TfPose {
    double t[3];
    double q[4];  // x, y, z, w
};

/// Camera "kinect": 16UC1 depth (2000 + i mm) on kinect_depth_optical and bgr8 color (B 10, G 20,
/// R 30) 5 ms later on kinect_rgb_optical, 30 Hz from t = 100 s, both with plumb_bob
/// camera_info (f 7 and 7.5); /tf_static /world -> kinect_base -> kinect_depth_optical ->
/// kinect_rgb_optical. Camera "xtion": 32FC1 depth 1.25 m with a NaN at (0, 0), posed world ->
/// xtion_optical on /tf.
void WriteTwoCameraBag(const std::string& file, int frames, const TfPose& world_base, const TfPose& base_depth,
                       const TfPose& depth_color, const TfPose& world_b);
/// Camera "cam": rgb8 color and a mono16 IR topic, no tf.
void WriteColorOnlyBag(const std::string& file);
/// Only an empty /tf message.
void WriteTfOnlyBag(const std::string& file);
/// A 16UC1 image with no camera_info.
void WriteDepthWithoutInfoBag(const std::string& file);
/// A 16UC1 image whose camera_info has the equidistant (fisheye) model.
void WriteFisheyeBag(const std::string& file);

}  // namespace percept::test
