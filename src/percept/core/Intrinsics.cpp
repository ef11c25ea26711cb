#include "percept/core/Intrinsics.hpp"

#include "percept/core/Limits.hpp"

#include "percept/core/Error.hpp"

#include <cmath>

namespace percept {

Intrinsics::Intrinsics(int width, int height, double fx, double fy, double cx, double cy,
                       const Distortion& distortion)
    : width_(width), height_(height), fx_(fx), fy_(fy), cx_(cx), cy_(cy),
      distortion_(distortion) {
    PERCEPT_ENSURE(width > 0 && height > 0, "image size must be positive, got {}x{}", width,
                   height);
    PERCEPT_ENSURE(width <= limits::kMaxImageSide && height <= limits::kMaxImageSide &&
                       std::int64_t{width} * height <= limits::kMaxImagePixels,
                   "image size {}x{} is larger than percept handles ({} px a side, {} MP)", width, height,
                   limits::kMaxImageSide, limits::kMaxImagePixels / 1'000'000);
    PERCEPT_ENSURE(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0,
                   "focal lengths must be positive and finite, got fx={} fy={}", fx, fy);
    PERCEPT_ENSURE(std::isfinite(cx) && std::isfinite(cy),
                   "principal point must be finite, got cx={} cy={}", cx, cy);
    for (double k : distortion) {
        PERCEPT_ENSURE(std::isfinite(k), "distortion coefficients must be finite");
        if (k != 0.0) has_distortion_ = true;
    }
}

Eigen::Matrix3d Intrinsics::K() const {
    Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
    k(0, 0) = fx_;
    k(1, 1) = fy_;
    k(0, 2) = cx_;
    k(1, 2) = cy_;
    return k;
}

Eigen::Vector2d Intrinsics::Distort(const Eigen::Vector2d& n) const {
    if (!has_distortion_) return n;
    const auto& d = distortion_;
    const double x = n.x(), y = n.y();
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double radial = (1 + d[0] * r2 + d[1] * r4 + d[4] * r6) /
                          (1 + d[5] * r2 + d[6] * r4 + d[7] * r6);
    const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
    const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
    return {xd, yd};
}

Eigen::Vector2d Intrinsics::Undistort(const Eigen::Vector2d& distorted) const {
    if (!has_distortion_) return distorted;
    const auto& d = distortion_;
    Eigen::Vector2d n = distorted;
    // Fixed-point iteration as in cv::undistortPoints, run to convergence.
    for (int i = 0; i < 50; ++i) {
        const double x = n.x(), y = n.y();
        const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
        const double icdist = (1 + d[5] * r2 + d[6] * r4 + d[7] * r6) /
                              (1 + d[0] * r2 + d[1] * r4 + d[4] * r6);
        const double dx = 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
        const double dy = d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
        const Eigen::Vector2d next((distorted.x() - dx) * icdist, (distorted.y() - dy) * icdist);
        if (!next.allFinite()) break;
        const double step = (next - n).squaredNorm();
        n = next;
        if (step < 1e-26) break;
    }
    return n;
}

Eigen::Vector2d Intrinsics::Project(const Eigen::Vector3d& p) const {
    const Eigen::Vector2d d = Distort(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
    return {fx_ * d.x() + cx_, fy_ * d.y() + cy_};
}

Eigen::Vector2d Intrinsics::Normalize(const Eigen::Vector2d& pixel) const {
    return Undistort(Eigen::Vector2d((pixel.x() - cx_) / fx_, (pixel.y() - cy_) / fy_));
}

Eigen::Vector3d Intrinsics::Unproject(const Eigen::Vector2d& pixel, double z) const {
    const Eigen::Vector2d n = Normalize(pixel);
    return {n.x() * z, n.y() * z, z};
}

bool Intrinsics::Contains(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width_ - 0.5 &&
           pixel.y() < height_ - 0.5;
}

Intrinsics Intrinsics::Resized(int new_width, int new_height) const {
    PERCEPT_ENSURE(!empty(), "cannot resize unset intrinsics");
    const double sx = static_cast<double>(new_width) / width_;
    const double sy = static_cast<double>(new_height) / height_;
    // Pixel centres: u' + 0.5 = s (u + 0.5).
    return Intrinsics(new_width, new_height, fx_ * sx, fy_ * sy, (cx_ + 0.5) * sx - 0.5,
                      (cy_ + 0.5) * sy - 0.5, distortion_);
}

std::string Intrinsics::ToString() const {
    return fmt::format("{}x{} fx={:.3f} fy={:.3f} cx={:.3f} cy={:.3f}{}", width_, height_, fx_,
                       fy_, cx_, cy_, has_distortion_ ? " (distortion)" : "");
}

}  // namespace percept
