#pragma once
/// Occupancy maps in ROS map_server format: a YAML file naming a PGM/PNG image.
///
/// YAML keys: image, resolution (m/cell), origin [x, y, yaw], negate, occupied_thresh,
/// free_thresh, mode (trinary (default), scale or raw). Reading follows map_server: a pixel's
/// occupancy is p = (255 - v) / 255 (v / 255 with negate); trinary: p > occupied_thresh is
/// occupied (100), p < free_thresh free (0), else unknown (-1); scale: in between maps linearly
/// to 0..99; raw: the pixel value is the cell value (255: unknown).

#include "percept/core/OccupancyGrid.hpp"

#include <filesystem>

namespace percept::io {

/// Throws percept::Error naming the file and field for a malformed YAML, a missing or unreadable
/// image, a non-positive resolution or inconsistent thresholds.
OccupancyGrid ReadOccupancyMap(const std::filesystem::path& yaml_file);

/// Writes `<name>.yaml` and `<name>.pgm` beside it: trinary when every cell is -1, 0 or 100
/// (the map_saver convention: 0 occupied, 254 free, 205 unknown), raw otherwise (lossless).
void WriteOccupancyMap(const std::filesystem::path& yaml_file, const OccupancyGrid& map);

}  // namespace percept::io
