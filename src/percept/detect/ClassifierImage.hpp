#pragma once
/// The image a person classifier looks at in a frame: the color image when the frame has one,
/// else the infrared image stretched between its 1st and 99th percentiles into 8-bit gray (dark
/// rooms, depth + IR cameras).
#include "percept/core/Frame.hpp"
#include "percept/detect/PersonClassifier.hpp"
#include <string>

namespace percept::detect {

enum class ImageKind { kColor, kIr, kNone };
const char* ToString(ImageKind k);

/// Which image ClassifierImage would take from the frame for `want`, without preparing it.
ImageKind AvailableImage(const Frame& frame, ImageKind want);

/// Chooses and prepares the image: `want` kColor or kIr asks for that stream only, kNone for
/// color when present, else IR. `buffer` holds the stretched IR (reused between frames); `out`
/// views the color image or the buffer. Returns the kind given, kNone (out empty) when the
/// frame lacks it.
ImageKind ClassifierImage(const Frame& frame, ImageKind want, Image<std::uint8_t>& buffer, ByteImage& out);

}  // namespace percept::detect
