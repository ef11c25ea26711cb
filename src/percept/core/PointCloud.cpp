#include "percept/core/PointCloud.hpp"

#include "percept/core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace percept {

PointCloud::PointCloud(int width, int height, ColorKind color) {
    Resize(width, height, color);
    SetAllInvalid();
}

PointCloud PointCloud::FromPoints(std::span<const Eigen::Vector3f> points) {
    PointCloud cloud(static_cast<int>(points.size()), points.empty() ? 0 : 1);
    for (std::size_t i = 0; i < points.size(); ++i) cloud.SetPoint(i, points[i]);
    return cloud;
}

void PointCloud::Resize(int width, int height, ColorKind color) {
    PERCEPT_ENSURE(width >= 0 && height >= 0, "invalid cloud size {}x{}", width, height);
    width_ = width;
    height_ = height;
    color_ = color;
    const std::size_t n = static_cast<std::size_t>(width) * height;
    x_.resize(n);
    y_.resize(n);
    z_.resize(n);
    intensity_.resize(color == ColorKind::kIntensity ? n : 0);
    rgb_.resize(color == ColorKind::kRgb ? 3 * n : 0);
}

void PointCloud::SetAllInvalid() {
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    std::fill(x_.begin(), x_.end(), nan);
    std::fill(y_.begin(), y_.end(), nan);
    std::fill(z_.begin(), z_.end(), nan);
    std::fill(intensity_.begin(), intensity_.end(), 0.0f);
    std::fill(rgb_.begin(), rgb_.end(), std::uint8_t{0});
}

bool PointCloud::IsValid(std::size_t i) const {
    return std::isfinite(x_[i]) && std::isfinite(y_[i]) && std::isfinite(z_[i]);
}

std::size_t PointCloud::CountValid() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < size(); ++i) n += IsValid(i) ? 1 : 0;
    return n;
}

void PointCloud::Transform(const Isometry3d& T) {
    const Eigen::Matrix3f r = T.linear().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    for (std::size_t i = 0; i < size(); ++i) {
        if (IsValid(i)) SetPoint(i, r * Point(i) + t);
    }
}

bool PointCloud::Bounds(Eigen::Vector3f& min, Eigen::Vector3f& max) const {
    bool any = false;
    for (std::size_t i = 0; i < size(); ++i) {
        if (!IsValid(i)) continue;
        const Eigen::Vector3f p = Point(i);
        if (!any) {
            min = max = p;
            any = true;
        } else {
            min = min.cwiseMin(p);
            max = max.cwiseMax(p);
        }
    }
    return any;
}

PointCloud PointCloud::Compacted() const {
    const std::size_t n = CountValid();
    PointCloud out(static_cast<int>(n), n == 0 ? 0 : 1, color_);
    std::size_t j = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        if (!IsValid(i)) continue;
        out.SetPoint(j, Point(i));
        if (color_ == ColorKind::kIntensity) out.intensity_[j] = intensity_[i];
        if (color_ == ColorKind::kRgb) std::copy_n(&rgb_[3 * i], 3, &out.rgb_[3 * j]);
        ++j;
    }
    return out;
}

}  // namespace percept
