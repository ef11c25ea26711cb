#pragma once
/// Pinhole camera intrinsics with OpenCV-compatible lens distortion.
///
/// Camera frame: x right, y down, z forward (metres). Pixel coordinates follow OpenCV: the
/// centre of the top-left pixel is (0, 0). Distortion coefficients are OpenCV's order
/// (k1, k2, p1, p2, k3, k4, k5, k6): the "plumb bob" / radial-tangential model, with the
/// rational model when k4..k6 are non-zero. Project() equals cv::projectPoints and
/// Unproject() inverts it (iteratively, like cv::undistortPoints).

#include <Eigen/Core>

#include <array>
#include <string>

namespace percept {

class Intrinsics {
public:
    using Distortion = std::array<double, 8>;  ///< k1, k2, p1, p2, k3, k4, k5, k6

    Intrinsics() = default;
    /// Throws percept::Error unless width, height > 0, fx, fy > 0 and all values are finite.
    Intrinsics(int width, int height, double fx, double fy, double cx, double cy,
               const Distortion& distortion = {});

    int width() const { return width_; }
    int height() const { return height_; }
    double fx() const { return fx_; }
    double fy() const { return fy_; }
    double cx() const { return cx_; }
    double cy() const { return cy_; }
    const Distortion& distortion() const { return distortion_; }
    bool HasDistortion() const { return has_distortion_; }
    /// True for a default-constructed (unset) object.
    bool empty() const { return width_ == 0; }

    /// The 3x3 camera matrix K.
    Eigen::Matrix3d K() const;

    /// Pixel of a point in the camera frame. Precondition: p_cam.z() > 0 (not checked; the
    /// result is not finite for z == 0).
    Eigen::Vector2d Project(const Eigen::Vector3d& p_cam) const;
    /// The point at depth z (metres along the optical axis) seen at `pixel`.
    Eigen::Vector3d Unproject(const Eigen::Vector2d& pixel, double z) const;
    /// The normalized image coordinates (x/z, y/z) of the ray through `pixel` (undistorted).
    Eigen::Vector2d Normalize(const Eigen::Vector2d& pixel) const;

    /// Applies the lens distortion to normalized coordinates.
    Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const;
    /// Inverts Distort() by fixed-point iteration (converges for realistic lenses).
    Eigen::Vector2d Undistort(const Eigen::Vector2d& distorted) const;

    /// True when the pixel lies inside the image ([-0.5, width - 0.5) x [-0.5, height - 0.5)).
    bool Contains(const Eigen::Vector2d& pixel) const;

    /// The same camera at another resolution (e.g. a downscaled color image): scales fx, cx by
    /// new_width / width and fy, cy by new_height / height, with OpenCV's pixel-centre convention.
    Intrinsics Resized(int new_width, int new_height) const;

    /// "512x424 fx=365.0 fy=365.0 cx=256.0 cy=212.0 (distortion)" for messages.
    std::string ToString() const;

    bool operator==(const Intrinsics& other) const = default;

private:
    int width_ = 0;
    int height_ = 0;
    double fx_ = 0, fy_ = 0, cx_ = 0, cy_ = 0;
    Distortion distortion_{};
    bool has_distortion_ = false;
};

}  // namespace percept
