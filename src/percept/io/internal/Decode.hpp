#pragma once
// PNG and JPEG decoding with libpng and libjpeg directly (internal to io): their errors and
// warnings become percept::Error messages naming the file, where OpenCV's decoders print them
// to stderr ("libpng error: Read Error", "Premature end of JPEG file") before percept's line.
// Pixels are as cv::imread(IMREAD_UNCHANGED) gives them: BGR(A) order, 8 or 16 bits, gray kept
// gray, palettes and bit depths below 8 expanded.

#include <opencv2/core.hpp>

#include <filesystem>
#include <functional>
#include <optional>

namespace percept::io::internal {

/// The decoded image when `file` is a PNG or a JPEG of a kind decoded here; nullopt for other
/// formats (and CMYK JPEGs), which the caller gives to OpenCV. Throws percept::Error naming the
/// file for a corrupt or truncated file (a JPEG's "premature end" warning included: no
/// partially grey image comes back). `check_size(width, height)` runs on the header's size
/// before any pixel is decoded (and may throw: a decompression bomb, an unexpected size).
std::optional<cv::Mat> DecodePngOrJpeg(const std::filesystem::path& file,
                                       const std::function<void(long long width, long long height)>& check_size);

}  // namespace percept::io::internal
