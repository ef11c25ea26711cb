#pragma once
// Shared by the calibration-format readers (CalibrationFormats.cpp, CalibrationOpenCv.cpp).
#include "percept/core/Camera.hpp"
#include "percept/core/Error.hpp"

#include <Eigen/Core>

#include <exception>
#include <filesystem>
#include <string>

namespace percept::io {

/// Throws unless R is a finite rotation matrix.
void CheckRotation(const Eigen::Matrix3d& R, const std::string& camera);

/// An RGB-only camera from K, distortion and the pose X_cam = R X_world + t (metres), checked.
CameraInfo RgbCamera(const std::string& id, const std::string& sensor, int w, int h, const Eigen::Matrix3d& K,
                     const Intrinsics::Distortion& d, const Eigen::Matrix3d& R_cam_world,
                     const Eigen::Vector3d& t_cam_world);

/// Runs `read` and prefixes any error (a parser's or percept's) with the file's name.
template <typename Read>
auto NamingTheFile(const std::filesystem::path& file, Read&& read) -> decltype(read()) {
    try {
        return read();
    } catch (const std::exception& e) {
        PERCEPT_THROW("{}: {}", file.string(), e.what());
    }
}

}  // namespace percept::io
