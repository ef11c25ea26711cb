// Compiled as C++17 (see RosbagReader.hpp); only when PERCEPT_WITH_ROSBAG.
#include "RosbagReader.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include <stdexcept>

namespace percept::io::internal {
namespace {

std::int64_t Ns(const ros::Time& t) { return static_cast<std::int64_t>(t.sec) * 1000000000 + static_cast<std::int64_t>(t.nsec); }

BagImage ToImage(const rosbag::MessageInstance& m, const sensor_msgs::Image& im, bool pixels) {
    BagImage b;
    b.topic = m.getTopic();
    b.encoding = im.encoding;
    b.frame = im.header.frame_id;
    b.width = im.width;
    b.height = im.height;
    b.step = im.step;
    b.big_endian = im.is_bigendian != 0;
    b.stamp_ns = Ns(im.header.stamp);
    b.bag_ns = Ns(m.getTime());
    if (pixels) b.data = im.data;
    return b;
}

}  // namespace

BagSummary ReadBagSummary(const std::string& file) {
    rosbag::Bag bag;
    bag.open(file, rosbag::bagmode::Read);
    BagSummary s;
    rosbag::View all(bag);
    for (const rosbag::MessageInstance& m : all) {
        ++s.messages;
        const std::string& type = m.getDataType();
        if (type == "sensor_msgs/Image") {
            const std::string& topic = m.getTopic();
            const std::int64_t t = Ns(m.getTime());
            if (!s.first_image.count(topic)) {
                const auto im = m.instantiate<sensor_msgs::Image>();
                if (!im) throw std::runtime_error(topic + " holds no readable sensor_msgs/Image");
                s.first_image[topic] = ToImage(m, *im, false);
                s.image_span[topic] = {t, t};
            }
            ++s.image_count[topic];
            s.image_span[topic].second = t;
        } else if (type == "sensor_msgs/CameraInfo") {
            if (!s.camera_info.count(m.getTopic())) {
                if (const auto c = m.instantiate<sensor_msgs::CameraInfo>()) {
                    BagCameraInfo info;
                    info.frame = c->header.frame_id;
                    info.model = c->distortion_model;
                    info.width = c->width;
                    info.height = c->height;
                    info.D = c->D;
                    for (int i = 0; i < 9; ++i) info.K[static_cast<std::size_t>(i)] = c->K[static_cast<std::size_t>(i)];
                    s.camera_info[m.getTopic()] = info;
                }
            }
        } else if (type == "tf2_msgs/TFMessage" || type == "tf/tfMessage") {
            if (const auto tf = m.instantiate<tf2_msgs::TFMessage>()) {
                for (const auto& x : tf->transforms) {
                    BagTransform b;
                    b.parent = x.header.frame_id;
                    b.child = x.child_frame_id;
                    b.t = {x.transform.translation.x, x.transform.translation.y, x.transform.translation.z};
                    b.q = {x.transform.rotation.x, x.transform.rotation.y, x.transform.rotation.z, x.transform.rotation.w};
                    s.transforms.push_back(b);
                }
            }
        }
    }
    return s;
}

void ForEachImage(const std::string& file, const std::vector<std::string>& topics, const std::function<void(BagImage&)>& fn) {
    rosbag::Bag bag;
    bag.open(file, rosbag::bagmode::Read);
    rosbag::View images(bag, rosbag::TopicQuery(topics));
    for (const rosbag::MessageInstance& m : images) {
        const auto im = m.instantiate<sensor_msgs::Image>();
        if (!im) continue;
        BagImage b = ToImage(m, *im, true);
        fn(b);
    }
}

}  // namespace percept::io::internal
