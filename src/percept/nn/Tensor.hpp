#pragma once
/// A dense float tensor in TensorFlow's layout (NHWC for images), the currency of percept::nn.

#include <cstddef>
#include <string>
#include <vector>

namespace percept::nn {

struct Tensor {
    std::vector<int> shape;  ///< e.g. {1, H, W, C}
    std::vector<float> data; ///< row-major over shape

    Tensor() = default;
    explicit Tensor(std::vector<int> s) : shape(std::move(s)), data(NumElements(shape)) {}

    static std::size_t NumElements(const std::vector<int>& s) {
        std::size_t n = 1;
        for (int d : s) n *= static_cast<std::size_t>(d < 0 ? 0 : d);
        return n;
    }
    std::size_t size() const { return data.size(); }
    /// "1x25x25x17"
    std::string ShapeString() const;
};

/// A TF conv filter of rank 4 (H x W x I x O, or H x W x C x multiplier for a depthwise one)
/// reordered to OpenCV DNN's O x I x H x W (depthwise: O = c * multiplier + m, I = 1).
std::vector<float> FilterToOihw(const Tensor& filter, bool depthwise);

}  // namespace percept::nn
