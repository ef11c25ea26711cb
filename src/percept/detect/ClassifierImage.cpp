#include "percept/detect/ClassifierImage.hpp"

#include "percept/cloud/CloudGenerator.hpp"

#include <algorithm>
#include <cmath>

namespace percept::detect {

const char* ToString(ImageKind k) {
    switch (k) {
        case ImageKind::kColor: return "color";
        case ImageKind::kIr: return "ir";
        case ImageKind::kNone: return "none";
    }
    return "?";
}

ImageKind AvailableImage(const Frame& frame, ImageKind want) {
    if (!frame.color.empty() && want != ImageKind::kIr) return ImageKind::kColor;
    if (!frame.ir.empty() && want != ImageKind::kColor) return ImageKind::kIr;
    return ImageKind::kNone;
}

ImageKind ClassifierImage(const Frame& frame, ImageKind want, Image<std::uint8_t>& buffer, ByteImage& out) {
    const ImageKind kind = AvailableImage(frame, want);
    if (kind == ImageKind::kColor) {
        out = ByteImage(frame.color.data(), frame.color.width(), frame.color.height(), 3);
        return ImageKind::kColor;
    }
    if (kind == ImageKind::kIr) {
        float lo = 0, hi = 1;
        cloud::IrPercentiles(frame.ir, 1.0, 99.0, lo, hi);
        const float scale = 255.0f / std::max(1.0f, hi - lo);
        buffer.Resize(frame.ir.width(), frame.ir.height(), 1);
        const std::uint16_t* src = frame.ir.data();
        std::uint8_t* dst = buffer.data();
        for (std::size_t i = 0; i < frame.ir.size(); ++i)
            dst[i] = static_cast<std::uint8_t>(std::clamp((src[i] - lo) * scale, 0.0f, 255.0f));
        out = ByteImage(buffer.data(), buffer.width(), buffer.height(), 1);
        return ImageKind::kIr;
    }
    out = ByteImage();
    return ImageKind::kNone;
}

}  // namespace percept::detect
