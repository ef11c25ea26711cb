#pragma once
/// An organized point cloud stored as a structure of arrays.
///
/// A cloud has width x height points (height == 1: unorganized). Point i of an organized cloud
/// comes from pixel (i % width, i / width). Invalid points (no depth) have NaN coordinates, as in
/// PCL's organized clouds. Each point has x, y, z (metres, in the frame the cloud is expressed
/// in) and optionally one of: an intensity (float) or an 8-bit RGB color.

#include "percept/core/Transform.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace percept {

class PointCloud {
public:
    enum class ColorKind { kNone, kIntensity, kRgb };

    PointCloud() = default;
    /// A cloud of width x height invalid (NaN) points. Preconditions: width, height >= 0.
    PointCloud(int width, int height, ColorKind color = ColorKind::kNone);

    /// An unorganized cloud (height 1) holding `points`.
    static PointCloud FromPoints(std::span<const Eigen::Vector3f> points);

    /// Changes size and color kind, keeping allocations when large enough. Point values are
    /// unspecified afterwards; call SetAllInvalid() to reset them.
    void Resize(int width, int height, ColorKind color);
    /// Sets every coordinate to NaN (and colors to 0).
    void SetAllInvalid();

    int width() const { return width_; }
    int height() const { return height_; }
    std::size_t size() const { return x_.size(); }
    bool empty() const { return x_.empty(); }
    bool organized() const { return height_ > 1; }
    ColorKind color_kind() const { return color_; }

    std::span<float> x() { return x_; }
    std::span<float> y() { return y_; }
    std::span<float> z() { return z_; }
    std::span<const float> x() const { return x_; }
    std::span<const float> y() const { return y_; }
    std::span<const float> z() const { return z_; }
    /// Empty unless color_kind() == kIntensity.
    std::span<float> intensity() { return intensity_; }
    std::span<const float> intensity() const { return intensity_; }
    /// 3 bytes per point (R, G, B); empty unless color_kind() == kRgb.
    std::span<std::uint8_t> rgb() { return rgb_; }
    std::span<const std::uint8_t> rgb() const { return rgb_; }

    Eigen::Vector3f Point(std::size_t i) const { return {x_[i], y_[i], z_[i]}; }
    void SetPoint(std::size_t i, const Eigen::Vector3f& p) {
        x_[i] = p.x();
        y_[i] = p.y();
        z_[i] = p.z();
    }
    /// A point is valid when all three coordinates are finite.
    bool IsValid(std::size_t i) const;
    std::size_t CountValid() const;

    /// Applies T to every valid point (p := T * p) in place.
    void Transform(const Isometry3d& T);

    /// Axis-aligned bounds of the valid points; false when there is none.
    bool Bounds(Eigen::Vector3f& min, Eigen::Vector3f& max) const;

    /// A copy with the invalid points removed (unorganized).
    PointCloud Compacted() const;

private:
    int width_ = 0;
    int height_ = 0;
    ColorKind color_ = ColorKind::kNone;
    std::vector<float> x_, y_, z_;
    std::vector<float> intensity_;
    std::vector<std::uint8_t> rgb_;
};

}  // namespace percept
