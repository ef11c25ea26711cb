#pragma once
// OpenCV's stereo photos (Debian's opencv-doc, fetched by scripts/fetch-calib-images.sh).
#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <vector>

namespace percept::test {

/// left01..14.jpg or right01..14.jpg (13 photos, no 10); empty when any is missing.
inline std::vector<std::filesystem::path> StereoPhotos(const std::string& side) {
    std::vector<std::filesystem::path> out;
    const std::filesystem::path dir = std::filesystem::path(PERCEPT_SOURCE_DIR) / "models" / "opencv-doc";
    for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
        const std::filesystem::path p = dir / fmt::format("{}{:02d}.jpg", side, i);
        if (!std::filesystem::exists(p)) return {};
        out.push_back(p);
    }
    return out;
}

}  // namespace percept::test

#define PERCEPT_REQUIRE_STEREO_PHOTOS(var, side)                                               \
    const auto var = ::percept::test::StereoPhotos(side);                                      \
    if (var.empty()) GTEST_SKIP() << "OpenCV's stereo photos not found in models/opencv-doc: " \
                                     "run scripts/fetch-calib-images.sh"
