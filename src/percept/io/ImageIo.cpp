#include "percept/io/ImageIo.hpp"

#include "percept/core/Files.hpp"
#include "percept/core/Limits.hpp"

#include "percept/io/internal/Decode.hpp"
#include "percept/io/internal/Png.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <utility>

namespace percept::io {
namespace {

std::string DepthName(int depth) {
    switch (depth) {
        case CV_8U: return "8-bit";
        case CV_8S: return "8-bit signed";
        case CV_16U: return "16-bit";
        case CV_16S: return "16-bit signed";
        case CV_32S: return "32-bit integer";
        case CV_32F: return "32-bit float";
        case CV_64F: return "64-bit float";
        default: return "unknown depth";
    }
}

// Before any decoding: OpenCV's own bound on decoded pixels (every format it reads) set to
// percept's, unless the user set one; read by OpenCV once, at its first decode.
void LimitDecodedPixels() {
    static const bool once = [] {
        ::setenv("OPENCV_IO_MAX_IMAGE_PIXELS", std::to_string(limits::kMaxImagePixels).c_str(), 0);
        return true;
    }();
    (void)once;
}

cv::Mat Load(const std::filesystem::path& file, int flags, ExpectedSize expected = {}) {
    RequireRegularFile(file, "image file");
    LimitDecodedPixels();
    // PNG and JPEG: decoded here, so that their errors reach the message, not stderr; a
    // decompression bomb or a wrong size is refused from the header, before decoding.
    const auto check = [&](long long w, long long h) {
        if (w > limits::kMaxImageSide || h > limits::kMaxImageSide || w * h > limits::kMaxImagePixels)
            PERCEPT_THROW("{}: the image is {}x{}, larger than percept reads ({} MP)", file.string(), w, h,
                          limits::kMaxImagePixels / 1'000'000);
        if ((expected.width > 0 && w != expected.width) || (expected.height > 0 && h != expected.height))
            PERCEPT_THROW("{}: image is {}x{}, expected {}x{}", file.string(), w, h,
                          expected.width > 0 ? std::to_string(expected.width) : "any",
                          expected.height > 0 ? std::to_string(expected.height) : "any");
    };
    if (flags == cv::IMREAD_UNCHANGED || flags == (cv::IMREAD_ANYDEPTH | cv::IMREAD_UNCHANGED))
        if (auto decoded = internal::DecodePngOrJpeg(file, check)) return *decoded;
    cv::Mat m;
    try {
        m = cv::imread(file.string(), flags);
    } catch (const cv::Exception& e) {
        PERCEPT_THROW("{}: cannot decode the image: {}", file.string(), e.what());
    }
    if (m.empty()) {
        PERCEPT_THROW("{}: cannot decode the image (truncated, or not an image format OpenCV reads)",
                      file.string());
    }
    return m;
}

void CheckSize(const std::filesystem::path& file, const cv::Mat& m, ExpectedSize e) {
    if ((e.width > 0 && m.cols != e.width) || (e.height > 0 && m.rows != e.height)) {
        PERCEPT_THROW("{}: image is {}x{}, expected {}x{}", file.string(), m.cols, m.rows,
                      e.width > 0 ? std::to_string(e.width) : "any",
                      e.height > 0 ? std::to_string(e.height) : "any");
    }
}

template <typename T>
Image<T> FromMat(const cv::Mat& m) {
    Image<T> out(m.cols, m.rows, m.channels());
    const std::size_t row_bytes = static_cast<std::size_t>(m.cols) * m.channels() * sizeof(T);
    for (int y = 0; y < m.rows; ++y) std::memcpy(out.Row(y), m.ptr(y), row_bytes);
    return out;
}

template <typename T>
cv::Mat WrapMat(const Image<T>& image, int type) {
    // imwrite does not modify the data; the const_cast only satisfies cv::Mat's constructor.
    return cv::Mat(image.height(), image.width(), CV_MAKETYPE(type, image.channels()),
                   const_cast<T*>(image.data()));
}

void Save(const std::filesystem::path& file, const cv::Mat& m, const std::vector<int>& params) {
    bool ok = false;
    try {
        ok = cv::imwrite(file.string(), m, params);
    } catch (const cv::Exception& e) {
        PERCEPT_THROW("{}: cannot write the image: {}", file.string(), e.what());
    }
    if (!ok) PERCEPT_THROW("{}: cannot write the image (check the folder and the extension)",
                           file.string());
}

}  // namespace

Image<std::uint16_t> ReadImage16(const std::filesystem::path& file, ExpectedSize expected) {
    const cv::Mat m = Load(file, cv::IMREAD_ANYDEPTH | cv::IMREAD_UNCHANGED, expected);
    if (m.depth() != CV_16U || m.channels() != 1) {
        PERCEPT_THROW("{}: expected a single-channel 16-bit image, got {} with {} channel(s)",
                      file.string(), DepthName(m.depth()), m.channels());
    }
    CheckSize(file, m, expected);
    return FromMat<std::uint16_t>(m);
}

void WriteImage16(const std::filesystem::path& file, const Image<std::uint16_t>& image) {
    PERCEPT_ENSURE(image.channels() == 1 && !image.empty(),
                   "{}: a 16-bit image to write must be non-empty and single-channel",
                   file.string());
    // Sensor depth and IR are noisy in their low bits, where LZ77 matching finds little:
    // the Sub filter with run-length-only deflate is about 2.5x faster than OpenCV's defaults
    // and makes smaller files (measured on simulated Kinect v2 depth).
    internal::WriteGrayPng(file, image.data(), image.width(), image.height(), 16);
}

ColorImage ReadColor(const std::filesystem::path& file, ExpectedSize expected) {
    const cv::Mat m = Load(file, cv::IMREAD_UNCHANGED, expected);
    if (m.depth() != CV_8U) {
        PERCEPT_THROW("{}: expected an 8-bit color image, got {}", file.string(),
                      DepthName(m.depth()));
    }
    CheckSize(file, m, expected);
    cv::Mat rgb;
    switch (m.channels()) {
        case 1: cv::cvtColor(m, rgb, cv::COLOR_GRAY2RGB); break;
        case 3: cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB); break;
        case 4: cv::cvtColor(m, rgb, cv::COLOR_BGRA2RGB); break;
        default:
            PERCEPT_THROW("{}: expected 1, 3 or 4 channels, got {}", file.string(), m.channels());
    }
    return FromMat<std::uint8_t>(rgb);
}

void WriteColor(const std::filesystem::path& file, const ColorImage& image) {
    PERCEPT_ENSURE(image.channels() == 3 && !image.empty(),
                   "{}: a color image to write must be non-empty RGB", file.string());
    cv::Mat bgr;
    cv::cvtColor(WrapMat(image, CV_8U), bgr, cv::COLOR_RGB2BGR);
    const std::string ext = file.extension().string();
    if (ext == ".jpg" || ext == ".jpeg") {
        Save(file, bgr, {cv::IMWRITE_JPEG_QUALITY, 95});
    } else {
        Save(file, bgr, {cv::IMWRITE_PNG_COMPRESSION, 1});
    }
}

Image<std::uint8_t> ReadImage8(const std::filesystem::path& file, ExpectedSize expected) {
    const cv::Mat m = Load(file, cv::IMREAD_UNCHANGED, expected);
    if (m.depth() != CV_8U || m.channels() != 1) {
        PERCEPT_THROW("{}: expected a single-channel 8-bit image, got {} with {} channel(s)",
                      file.string(), DepthName(m.depth()), m.channels());
    }
    CheckSize(file, m, expected);
    return FromMat<std::uint8_t>(m);
}

void WriteImage8(const std::filesystem::path& file, const Image<std::uint8_t>& image) {
    PERCEPT_ENSURE(image.channels() == 1 && !image.empty(),
                   "{}: an 8-bit image to write must be non-empty and single-channel",
                   file.string());
    internal::WriteGrayPng(file, image.data(), image.width(), image.height(), 8);
}

}  // namespace percept::io
