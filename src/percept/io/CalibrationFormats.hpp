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

}  // namespace percept::io
