#pragma once
// The ROS side of the bag importer (internal). ROS 1's message headers do not compile as C++20
// (they rebind std::allocator<void>), so RosbagReader.cpp is compiled as C++17 and this header
// holds only standard types: percept's own headers stay out of it.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace percept::io::internal {

struct BagImage {
    std::string topic, encoding, frame;
    std::uint32_t width = 0, height = 0, step = 0;
    bool big_endian = false;
    std::int64_t stamp_ns = 0;  ///< header stamp (0 when the header has none)
    std::int64_t bag_ns = 0;    ///< when the bag recorded it
    std::vector<std::uint8_t> data;
};

struct BagCameraInfo {
    std::string frame, model;
    std::uint32_t width = 0, height = 0;
    std::vector<double> D;
    std::array<double, 9> K{};
};

struct BagTransform {
    std::string parent, child;
    std::array<double, 3> t{};
    std::array<double, 4> q{};  ///< x, y, z, w
};

struct BagSummary {
    std::size_t messages = 0;
    std::map<std::string, BagImage> first_image;  ///< per image topic, without its pixels
    std::map<std::string, std::size_t> image_count;
    std::map<std::string, std::pair<std::int64_t, std::int64_t>> image_span;  ///< bag times, ns
    std::map<std::string, BagCameraInfo> camera_info;  ///< the first of each topic
    std::vector<BagTransform> transforms;               ///< /tf and /tf_static, in bag order
};

/// Pass 1 over a bag. Throws std::runtime_error with the library's message.
BagSummary ReadBagSummary(const std::string& file);
/// Pass 2: every image of `topics`, in bag order.
void ForEachImage(const std::string& file, const std::vector<std::string>& topics, const std::function<void(BagImage&)>& fn);

}  // namespace percept::io::internal
