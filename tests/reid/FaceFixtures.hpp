#pragma once
// What the face network tests share: the synthetic image the TF.js reference tools also draw.
#include "percept/core/Image.hpp"

#include <cstdint>

namespace percept::test {

// v(x, y, c) = (7x + 13y + 50c + 3 ((x y) mod 31)) mod 256, as tools/tfjs-reference draws it.
inline ColorImage SyntheticFaceInput(int w, int h) {
    ColorImage im(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) im(x, y, c) = static_cast<std::uint8_t>((7 * x + 13 * y + 50 * c + 3 * ((x * y) % 31)) % 256);
    return im;
}

}  // namespace percept::test
