#pragma once
/// Multi-camera calibrations in other tools' formats, read into a percept network (RGB-only
/// cameras; world frame z up, metres). Each reader throws percept::Error naming the file and
/// the camera and field that is wrong.
#include "percept/core/Camera.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace percept::io {

/// The 4D Association / Shelf `calibration.json`: {"<id>": {"K": [9, row-major],
/// "RT": [12, row-major 3x4, world to camera], "imgSize": [w, h]}, ...}; metres, z up; no
/// distortion.
NetworkInfo ReadShelfCalibration(const std::filesystem::path& file);

/// CMU Panoptic `calibration_<sequence>.json`: {"cameras": [{"name", "type", "resolution":
/// [w, h], "K": 3x3, "distCoef": [k1, k2, p1, p2, k3], "R": 3x3, "t": 3x1}]} with
/// X_cam = R X_world + t, t in centimetres, the world's y axis pointing down. The world is
/// turned to z up (x, y, z) -> (x, z, −y) and scaled to metres. `types` keeps only cameras
/// of those types ("hd", "vga", "kinect-color"); empty: all.
NetworkInfo ReadPanopticCalibration(const std::filesystem::path& file, const std::vector<std::string>& types = {});

/// OpenCV FileStorage calibrations (YAML or XML, as cv::FileStorage writes them, e.g. the
/// output of OpenCV's calibration sample with the camera's pose added), one file per camera:
/// - intrinsics: `camera_matrix` (or `K`, `M`), `distortion_coefficients` (or
///   `dist_coeffs`, `D`; OpenCV's order k1 k2 p1 p2 [k3 [k4 k5 k6]]), `image_width` and
///   `image_height` (or `image_size` [w, h]);
/// - pose, X_cam = R X_world + t (OpenCV's solvePnP / stereoCalibrate convention): `R` (3x3)
///   or `rvec` (Rodrigues, 3 values), and `T`, `t` or `tvec` (3 values), in units of `unit_m`
///   metres (0.001 for millimetres). The world must be z up (the floor z = 0);
/// - the id: `camera_id` or `name` when present, else the file's stem.
/// The files' cameras are returned in the order given; ids must differ.
NetworkInfo ReadOpenCvCalibration(const std::vector<std::filesystem::path>& files, double unit_m = 1.0);

}  // namespace percept::io
