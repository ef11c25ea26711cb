#pragma once
/// Images: an owning Image<T> and non-owning ImageView<T>, interleaved channels, row-major.
///
/// Conventions: depth as uint16 millimetres (DepthImage) or float metres (DepthImageF), 0 (or
/// NaN for float) means "no measurement"; color as 8-bit RGB (ColorImage, 3 channels, R first);
/// infrared as uint16 (IrImage). Pixel (x, y): x is the column, y the row, (0, 0) top-left.

#include "percept/core/Error.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace percept {

/// A view of width x height pixels of `channels` interleaved values each. `row_stride` is in
/// elements (not bytes) and is at least width * channels. The view does not own its memory.
template <typename T>
class ImageView {
public:
    ImageView() = default;
    /// Preconditions: width, height >= 0; channels >= 1; row_stride == 0 (dense) or
    /// row_stride >= width * channels; data != nullptr unless the view is empty.
    ImageView(T* data, int width, int height, int channels = 1, std::ptrdiff_t row_stride = 0)
        : data_(data), width_(width), height_(height), channels_(channels),
          stride_(row_stride == 0 ? std::ptrdiff_t{width} * channels : row_stride) {
        PERCEPT_ENSURE(width >= 0 && height >= 0 && channels >= 1,
                       "invalid image view size {}x{}x{}", width, height, channels);
        PERCEPT_ENSURE(stride_ >= std::ptrdiff_t{width} * channels,
                       "row stride {} is shorter than a row ({} elements)", stride_,
                       width * channels);
        PERCEPT_ENSURE(data != nullptr || width * height == 0, "image view of null data");
    }
    /// A view of const elements from a view of mutable ones.
    template <typename U = T, typename = std::enable_if_t<std::is_const_v<U>>>
    ImageView(const ImageView<std::remove_const_t<T>>& other)  // NOLINT(implicit)
        : data_(other.data()), width_(other.width()), height_(other.height()),
          channels_(other.channels()), stride_(other.stride()) {}

    int width() const { return width_; }
    int height() const { return height_; }
    int channels() const { return channels_; }
    std::ptrdiff_t stride() const { return stride_; }
    bool empty() const { return width_ == 0 || height_ == 0; }
    bool Contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
    T* data() const { return data_; }
    T* Row(int y) const { return data_ + y * stride_; }
    /// Unchecked access; precondition: Contains(x, y) and 0 <= c < channels().
    T& operator()(int x, int y, int c = 0) const { return data_[y * stride_ + x * channels_ + c]; }

private:
    T* data_ = nullptr;
    int width_ = 0;
    int height_ = 0;
    int channels_ = 1;
    std::ptrdiff_t stride_ = 0;
};

/// An image that owns its pixels (dense rows). Invariant: the buffer holds exactly
/// width * height * channels elements.
template <typename T>
class Image {
public:
    Image() = default;
    /// Preconditions: width, height >= 0; channels >= 1.
    Image(int width, int height, int channels = 1, T fill = T{}) {
        Resize(width, height, channels);
        Fill(fill);
    }

    /// Changes the size; keeps the allocation when it is large enough (values are unspecified
    /// after a size change, unchanged when the size is the same).
    void Resize(int width, int height, int channels = 1) {
        PERCEPT_ENSURE(width >= 0 && height >= 0 && channels >= 1, "invalid image size {}x{}x{}",
                       width, height, channels);
        width_ = width;
        height_ = height;
        channels_ = channels;
        pixels_.resize(static_cast<std::size_t>(width) * height * channels);
    }
    void Fill(T value) { std::fill(pixels_.begin(), pixels_.end(), value); }

    int width() const { return width_; }
    int height() const { return height_; }
    int channels() const { return channels_; }
    bool empty() const { return width_ == 0 || height_ == 0; }
    bool Contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
    /// Number of elements (pixels x channels).
    std::size_t size() const { return pixels_.size(); }
    std::size_t SizeBytes() const { return pixels_.size() * sizeof(T); }
    T* data() { return pixels_.data(); }
    const T* data() const { return pixels_.data(); }
    T* Row(int y) { return pixels_.data() + static_cast<std::size_t>(y) * width_ * channels_; }
    const T* Row(int y) const {
        return pixels_.data() + static_cast<std::size_t>(y) * width_ * channels_;
    }
    /// Unchecked access; precondition: Contains(x, y) and 0 <= c < channels().
    T& operator()(int x, int y, int c = 0) {
        return pixels_[(static_cast<std::size_t>(y) * width_ + x) * channels_ + c];
    }
    const T& operator()(int x, int y, int c = 0) const {
        return pixels_[(static_cast<std::size_t>(y) * width_ + x) * channels_ + c];
    }
    /// Checked access: throws percept::Error outside the image.
    const T& At(int x, int y, int c = 0) const {
        PERCEPT_ENSURE(Contains(x, y) && c >= 0 && c < channels_,
                       "pixel ({}, {}, {}) outside a {}x{}x{} image", x, y, c, width_, height_,
                       channels_);
        return (*this)(x, y, c);
    }

    ImageView<T> View() { return {pixels_.data(), width_, height_, channels_}; }
    ImageView<const T> View() const { return {pixels_.data(), width_, height_, channels_}; }

    bool operator==(const Image& other) const = default;

private:
    int width_ = 0;
    int height_ = 0;
    int channels_ = 1;
    std::vector<T> pixels_;
};

using DepthImage = Image<std::uint16_t>;  ///< depth in millimetres (or the camera's raw unit), 0 = none
using DepthImageF = Image<float>;         ///< depth in metres, NaN or 0 = none
using ColorImage = Image<std::uint8_t>;   ///< 8-bit RGB, 3 channels
using IrImage = Image<std::uint16_t>;     ///< infrared intensity, 16 bits
using LabelImage = Image<std::uint8_t>;   ///< per-pixel class labels

}  // namespace percept
