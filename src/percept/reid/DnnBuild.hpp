#pragma once
/// Internal to reid's .cpp files (it includes OpenCV): the pieces shared by the face networks
/// that reid builds layer by layer in OpenCV DNN from face-api's weight manifests.

#include "percept/core/Error.hpp"
#include "percept/core/Image.hpp"
#include "percept/nn/Tensor.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <opencv2/dnn.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace percept::reid::dnn_build {

/// Named weights into layers of one cv::dnn::Net, with the checks every builder needs.
class Layers {
public:
    /// `what`: the model file, `kind`: e.g. "face recognition", both for messages.
    Layers(const std::map<std::string, nn::Tensor>& w, std::string what, std::string kind, cv::dnn::Net& net)
        : w_(w), what_(std::move(what)), kind_(std::move(kind)), net_(net) {}

    /// The tensor `name` of exactly `shape`, every value finite; throws naming the file.
    const nn::Tensor& Weight(const std::string& name, const std::vector<int>& shape) const {
        const auto it = w_.find(name);
        if (it == w_.end()) PERCEPT_THROW("{}: the weight '{}' is missing (not face-api's {} model?)", what_, name, kind_);
        if (it->second.shape != shape)
            PERCEPT_THROW("{}: the weight '{}' has shape {}, the {} net needs {}", what_, name, it->second.ShapeString(),
                          kind_, fmt::join(shape, "x"));
        for (float v : it->second.data)
            if (!std::isfinite(v)) PERCEPT_THROW("{}: the weight '{}' holds a non-finite value", what_, name);
        return it->second;
    }

    int Add(const std::string& name, const std::string& type, cv::dnn::LayerParams& lp, const std::vector<int>& inputs) {
        lp.name = name;
        lp.type = type;
        const int id = net_.addLayer(name, type, lp);
        for (std::size_t i = 0; i < inputs.size(); ++i) net_.connect(inputs[i], 0, id, static_cast<int>(i));
        return id;
    }

    /// A k x k convolution (TF's HWIO filters `f` times the per-output `scale`, plus `bias`),
    /// `groups` = cin for a depthwise one (filters k x k x cin x 1).
    int Conv(int x, const std::string& name, const nn::Tensor& f, int cin, int cout, int k, int stride, bool same,
             const std::vector<float>& scale, const std::vector<float>& bias, bool depthwise = false) {
        const std::vector<float> oihw = nn::FilterToOihw(f, depthwise);
        const std::size_t per_output = oihw.size() / static_cast<std::size_t>(cout);
        cv::Mat weights({cout, depthwise ? 1 : cin, k, k}, CV_32F);
        float* dst = weights.ptr<float>();
        for (std::size_t i = 0; i < oihw.size(); ++i) dst[i] = oihw[i] * scale[i / per_output];
        cv::Mat b(1, cout, CV_32F);
        for (int o = 0; o < cout; ++o) b.at<float>(0, o) = bias[static_cast<std::size_t>(o)];
        cv::dnn::LayerParams lp;
        lp.set("kernel_h", k);
        lp.set("kernel_w", k);
        lp.set("stride_h", stride);
        lp.set("stride_w", stride);
        lp.set("num_output", cout);
        if (depthwise) lp.set("group", cin);
        lp.set("bias_term", true);
        lp.set("pad_mode", same ? "SAME" : "VALID");
        lp.blobs.push_back(weights);
        lp.blobs.push_back(b);
        return Add(name, "Convolution", lp, {x});
    }

    const std::string& what() const { return what_; }

private:
    const std::map<std::string, nn::Tensor>& w_;
    std::string what_, kind_;
    cv::dnn::Net& net_;
};

/// Writes the `w` x `h` window at (x0, y0) of `im`, padded to a square with black (centred, as
/// face-api's padToSquare(true), or at the bottom and right as padToSquare(false)) and resized
/// to n x n with TF1's bilinear resampling (tf.image.resizeBilinear, no half-pixel centres:
/// source = destination * in / out), to `out` as planar RGB (v - sub[c]) / div.
inline void SquareResizeInto(const ColorImage& im, int x0, int y0, int w, int h, bool centred, int n,
                             const float sub[3], float div, float* out) {
    PERCEPT_ENSURE(w > 0 && h > 0 && im.channels() == 3, "a face network input must be a non-empty RGB image, got {}x{}x{}",
                   w, h, im.channels());
    const int side = std::max(w, h);
    const int diff = side - std::min(w, h);
    const int before = centred ? diff - static_cast<int>(std::lround(0.5 * diff)) : 0;
    const int ox = w < h ? before : 0, oy = h < w ? before : 0;
    auto at = [&](int x, int y, int c) -> float {  // the padded square, black outside the window
        x -= ox;
        y -= oy;
        return x >= 0 && y >= 0 && x < w && y < h ? float(im(x0 + x, y0 + y, c)) : 0.0f;
    };
    const double scale = double(side) / n;
    for (int y = 0; y < n; ++y) {
        const double sy = side == n ? y : y * scale;
        const int ya = static_cast<int>(std::floor(sy)), yb = std::min(side - 1, static_cast<int>(std::ceil(sy)));
        const double fy = sy - ya;
        for (int x = 0; x < n; ++x) {
            const double sx = side == n ? x : x * scale;
            const int xa = static_cast<int>(std::floor(sx)), xb = std::min(side - 1, static_cast<int>(std::ceil(sx)));
            const double fx = sx - xa;
            for (int c = 0; c < 3; ++c) {
                const double top = at(xa, ya, c) + (at(xb, ya, c) - at(xa, ya, c)) * fx;
                const double bottom = at(xa, yb, c) + (at(xb, yb, c) - at(xa, yb, c)) * fx;
                const float v = static_cast<float>(top + (bottom - top) * fy);
                out[(static_cast<std::size_t>(c) * n + y) * n + x] = (v - sub[c]) / div;
            }
        }
    }
}

}  // namespace percept::reid::dnn_build
