#pragma once
/// Reading and writing images with checks of size, channels and bit depth.
///
/// Depth and IR are single-channel 16-bit PNG (or TIFF on reading); color is 8-bit RGB in
/// memory, stored as PNG or JPEG. Every error names the file and says what was expected.

#include "percept/core/Image.hpp"

#include <filesystem>

namespace percept::io {

/// Expected image size; 0 means "any".
struct ExpectedSize {
    int width = 0;
    int height = 0;
};

/// Reads a single-channel 16-bit image (PNG, TIFF, PGM). Throws percept::Error when the file is
/// missing or unreadable, not 16-bit single-channel, or not of the expected size.
Image<std::uint16_t> ReadImage16(const std::filesystem::path& file, ExpectedSize expected = {});
/// Writes a single-channel 16-bit image as PNG (lossless). Throws on failure.
void WriteImage16(const std::filesystem::path& file, const Image<std::uint16_t>& image);

/// Reads an 8-bit image as RGB (gray is expanded, alpha dropped). Throws like ReadImage16.
ColorImage ReadColor(const std::filesystem::path& file, ExpectedSize expected = {});
/// Writes an RGB image; the format follows the extension (.png lossless, .jpg quality 95).
void WriteColor(const std::filesystem::path& file, const ColorImage& image);

/// Reads an 8-bit single-channel image (labels, masks).
Image<std::uint8_t> ReadImage8(const std::filesystem::path& file, ExpectedSize expected = {});
void WriteImage8(const std::filesystem::path& file, const Image<std::uint8_t>& image);

}  // namespace percept::io
