#pragma once
/// A rectangle of image pixels, as the face stages pass them around.

namespace percept::reid {

/// A rectangle in image pixels (x, y of the top-left corner).
struct PixelBox {
    int x = 0, y = 0, width = 0, height = 0;
};

/// Intersection over union of two boxes.
double BoxIou(const PixelBox& a, const PixelBox& b);

}  // namespace percept::reid
