// Writes the importer's test bags (RosbagTestBags.hpp); compiled as C++17.
#include "RosbagTestBags.hpp"

#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstring>

namespace percept::test {
namespace {

geometry_msgs::TransformStamped Tf(const std::string& parent, const std::string& child, const TfPose& T, double t_s) {
    geometry_msgs::TransformStamped x;
    x.header.frame_id = parent;
    x.header.stamp = ros::Time(t_s);
    x.child_frame_id = child;
    x.transform.translation.x = T.t[0];
    x.transform.translation.y = T.t[1];
    x.transform.translation.z = T.t[2];
    x.transform.rotation.x = T.q[0];
    x.transform.rotation.y = T.q[1];
    x.transform.rotation.z = T.q[2];
    x.transform.rotation.w = T.q[3];
    return x;
}

sensor_msgs::CameraInfo Info(const std::string& frame, int w, int h, double f, ros::Time t) {
    sensor_msgs::CameraInfo c;
    c.header.frame_id = frame;
    c.header.stamp = t;
    c.width = w;
    c.height = h;
    c.distortion_model = "plumb_bob";
    c.D = {0.1, -0.05, 0.001, 0.002, 0.0};
    c.K = {f, 0, w / 2.0 - 0.5, 0, f, h / 2.0 - 0.5, 0, 0, 1};
    return c;
}

sensor_msgs::Image Image(const std::string& frame, const std::string& encoding, int w, int h, ros::Time t, int bpp) {
    sensor_msgs::Image im;
    im.header.frame_id = frame;
    im.header.stamp = t;
    im.width = w;
    im.height = h;
    im.encoding = encoding;
    im.step = static_cast<std::uint32_t>(w * bpp);
    im.data.assign(static_cast<std::size_t>(im.step) * h, 0);
    return im;
}

}  // namespace

void WriteTwoCameraBag(const std::string& file, int frames, const TfPose& world_base, const TfPose& base_depth,
                       const TfPose& depth_color, const TfPose& world_b) {
    rosbag::Bag bag(file, rosbag::bagmode::Write);
    tf2_msgs::TFMessage statics;
    statics.transforms = {Tf("/world", "kinect_base", world_base, 100), Tf("kinect_base", "kinect_depth_optical", base_depth, 100),
                          Tf("kinect_depth_optical", "kinect_rgb_optical", depth_color, 100)};
    bag.write("/tf_static", ros::Time(100), statics);
    for (int i = 0; i < frames; ++i) {
        const ros::Time t(100.0 + i / 30.0);
        // Camera "kinect": 16UC1 depth (mm) and bgr8 color 5 ms later.
        auto depth = Image("kinect_depth_optical", "16UC1", 8, 6, t, 2);
        const std::uint16_t mm = static_cast<std::uint16_t>(2000 + i);
        for (std::size_t p = 0; p < depth.data.size(); p += 2) std::memcpy(&depth.data[p], &mm, 2);
        bag.write("/kinect/depth/image_raw", t, depth);
        bag.write("/kinect/depth/camera_info", t, Info("kinect_depth_optical", 8, 6, 7.0, t));
        const ros::Time tc = t + ros::Duration(0.005);
        auto color = Image("kinect_rgb_optical", "bgr8", 8, 6, tc, 3);
        for (std::size_t p = 0; p < color.data.size(); p += 3) color.data[p] = 10, color.data[p + 1] = 20, color.data[p + 2] = 30;
        bag.write("/kinect/rgb/image_color", tc, color);
        bag.write("/kinect/rgb/camera_info", tc, Info("kinect_rgb_optical", 8, 6, 7.5, tc));
        // Camera "xtion": 32FC1 depth in metres with a NaN hole; its pose on /tf.
        auto fdepth = Image("xtion_optical", "32FC1", 4, 4, t, 4);
        for (std::size_t p = 0; p < fdepth.data.size(); p += 4) {
            const float v = p == 0 ? std::nanf("") : 1.25f;
            std::memcpy(&fdepth.data[p], &v, 4);
        }
        bag.write("/xtion/depth/image", t, fdepth);
        bag.write("/xtion/depth/camera_info", t, Info("xtion_optical", 4, 4, 3.0, t));
        tf2_msgs::TFMessage tf;
        tf.transforms = {Tf("world", "xtion_optical", world_b, t.toSec())};
        bag.write("/tf", t, tf);
    }
}

void WriteColorOnlyBag(const std::string& file) {
    rosbag::Bag bag(file, rosbag::bagmode::Write);
    for (int i = 0; i < 3; ++i) {
        const ros::Time t(5.0 + i * 0.1);
        bag.write("/cam/image", t, Image("cam_optical", "rgb8", 4, 2, t, 3));
        bag.write("/cam/camera_info", t, Info("cam_optical", 4, 2, 3.0, t));
        bag.write("/cam/ir", t, Image("cam_optical", "mono16", 4, 2, t, 2));
    }
}

void WriteTfOnlyBag(const std::string& file) {
    rosbag::Bag bag(file, rosbag::bagmode::Write);
    tf2_msgs::TFMessage tf;
    bag.write("/tf", ros::Time(1), tf);
}

void WriteDepthWithoutInfoBag(const std::string& file) {
    rosbag::Bag bag(file, rosbag::bagmode::Write);
    bag.write("/cam/depth", ros::Time(1), Image("f", "16UC1", 4, 2, ros::Time(1), 2));
}

void WriteFisheyeBag(const std::string& file) {
    rosbag::Bag bag(file, rosbag::bagmode::Write);
    auto info = Info("f", 4, 2, 3.0, ros::Time(1));
    info.distortion_model = "equidistant";
    bag.write("/cam/depth", ros::Time(1), Image("f", "16UC1", 4, 2, ros::Time(1), 2));
    bag.write("/cam/camera_info", ros::Time(1), info);
}

}  // namespace percept::test
