#pragma once
// A fast PNG writer for single-channel 8- and 16-bit images (internal to io), using libpng
// directly with a fixed row filter. OpenCV's writer lets libpng try every filter on every row,
// which triples the time for sensor images without making them noticeably smaller.

#include <cstdint>
#include <filesystem>

namespace percept::io::internal {

/// Writes `data` (row-major, width * height values of `bits` 8 or 16) as a grayscale PNG.
/// Throws percept::Error on failure.
void WriteGrayPng(const std::filesystem::path& file, const void* data, int width, int height,
                  int bits);

}  // namespace percept::io::internal
