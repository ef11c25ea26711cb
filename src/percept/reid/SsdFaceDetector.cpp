#include "percept/reid/SsdFaceDetector.hpp"

#include "percept/core/Error.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/nn/TfjsGraph.hpp"
#include "percept/reid/DnnBuild.hpp"

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace percept::reid {
namespace fs = std::filesystem;

PixelBox SsdFace::Rounded() const {
    const int x0 = static_cast<int>(std::lround(x)), y0 = static_cast<int>(std::lround(y));
    return {x0, y0, static_cast<int>(std::lround(x + width)) - x0, static_cast<int>(std::lround(y + height)) - y0};
}

namespace {

constexpr int kShippedInput = 512;
constexpr int kShippedAnchors = 5118;
constexpr int kLayers = 6;
constexpr int kAnchorsPerCell[kLayers] = {3, 6, 6, 6, 6, 6};
constexpr const char* kBoxOutput[kLayers] = {"box0", "box1", "box2", "box3", "box4", "box5"};
constexpr const char* kClassOutput[kLayers] = {"class0", "class1", "class2", "class3", "class4", "class5"};

using Anchor = std::array<float, 4>;  // ymin, xmin, ymax, xmax

// The side of a feature map after `halvings` stride-2 SAME convolutions of an n x n input.
int Halved(int n, int halvings) {
    for (int i = 0; i < halvings; ++i) n = (n + 1) / 2;
    return n;
}
// The grid of each predictor layer: pair 11 (4 halvings), pair 13 (5), the extras (6..9).
std::array<int, kLayers> Grids(int input) {
    return {Halved(input, 4), Halved(input, 5), Halved(input, 6), Halved(input, 7), Halved(input, 8), Halved(input, 9)};
}

}  // namespace

// Anchors on the grids of `input` (TF's multiple grid anchor generator: the same box shapes in
// every cell, centred at (i + 0.5) / grid at 512), each layer's shapes and cell spacing those of
// the shipped anchors in pixels: a layer's filters were trained on objects of a size in pixels,
// which a smaller input does not change.
std::vector<std::array<float, 4>> SsdAnchors(int input, const std::vector<std::array<float, 4>>& shipped) {
    PERCEPT_ENSURE(shipped.size() == kShippedAnchors, "SSD anchors: {} shipped anchors, expected {}", shipped.size(),
                   kShippedAnchors);
    const auto shipped_grids = Grids(kShippedInput), grids = Grids(input);
    const float to_input = float(kShippedInput) / float(input);
    std::vector<Anchor> out;
    std::size_t first = 0;  // the first shipped anchor of each layer: its shapes
    for (int l = 0; l < kLayers; ++l) {
        const int a_n = kAnchorsPerCell[l], g = grids[static_cast<std::size_t>(l)];
        // A cell's centre in the input: the layer's stride (16 px doubling per layer) times
        // (i + 0.5), which is (i + 0.5) / grid when the grid divides the input (512), and where it
        // does not (an odd grid of a stride-2 SAME conv) keeps each cell over its own pixels.
        const float stride = float(1 << (4 + l)) / float(input);
        for (int y = 0; y < g; ++y)
            for (int x = 0; x < g; ++x)
                for (int a = 0; a < a_n; ++a) {
                    const Anchor& s = shipped[first + static_cast<std::size_t>(a)];
                    const float h = (s[2] - s[0]) * to_input, w = (s[3] - s[1]) * to_input;
                    const float cy = (float(y) + 0.5f) * stride, cx = (float(x) + 0.5f) * stride;
                    out.push_back({cy - 0.5f * h, cx - 0.5f * w, cy + 0.5f * h, cx + 0.5f * w});
                }
        const int sg = shipped_grids[static_cast<std::size_t>(l)];
        first += static_cast<std::size_t>(sg) * sg * a_n;
    }
    return out;
}

namespace {

float Iou(const Anchor& a, const Anchor& b) {
    const float area_a = (a[2] - a[0]) * (a[3] - a[1]), area_b = (b[2] - b[0]) * (b[3] - b[1]);
    if (area_a <= 0 || area_b <= 0) return 0;
    const float ih = std::max(0.f, std::min(a[2], b[2]) - std::max(a[0], b[0]));
    const float iw = std::max(0.f, std::min(a[3], b[3]) - std::max(a[1], b[1]));
    const float inter = ih * iw;
    return inter / (area_a + area_b - inter);
}

class Builder {
public:
    Builder(const std::map<std::string, nn::Tensor>& w, const std::string& what, cv::dnn::Net& net)
        : l_(w, what, "SSD MobileNet v1 face detector", net) {}

    void Build() {
        int x = Pointwise(0, "MobilenetV1/Conv2d_0_pointwise", 3, 32, 3, 2);
        constexpr int out_channels[14] = {32, 64, 128, 128, 256, 256, 512, 512, 512, 512, 512, 512, 1024, 1024};
        int conv11 = -1;
        for (int i = 1; i <= 13; ++i) {
            const int stride = (i == 2 || i == 4 || i == 6 || i == 12) ? 2 : 1;
            const int cin = out_channels[i - 1], cout = out_channels[i];
            x = Depthwise(x, fmt::format("MobilenetV1/Conv2d_{}_depthwise", i), cin, stride);
            x = Pointwise(x, fmt::format("MobilenetV1/Conv2d_{}_pointwise", i), cin, cout, 1, 1);
            if (i == 11) conv11 = x;
        }
        const int conv13 = x;
        constexpr int extra[9] = {1024, 256, 512, 128, 256, 128, 256, 64, 128};
        std::array<int, 8> e{};
        int y = conv13;
        for (int i = 0; i < 8; ++i) {
            const bool strided = i % 2 == 1;
            y = e[static_cast<std::size_t>(i)] =
                Pointwise(y, fmt::format("Prediction/Conv2d_{}_pointwise", i), extra[i], extra[i + 1], strided ? 3 : 1,
                          strided ? 2 : 1);
        }
        const int sources[kLayers] = {conv11, conv13, e[1], e[3], e[5], e[7]};
        const int channels[kLayers] = {512, 1024, 512, 256, 256, 128};
        for (int l = 0; l < kLayers; ++l) {
            const std::string p = fmt::format("Prediction/BoxPredictor_{}/", l);
            Predictor(sources[l], p + "BoxEncodingPredictor", channels[l], kAnchorsPerCell[l] * 4, kBoxOutput[l]);
            Predictor(sources[l], p + "ClassPredictor", channels[l], kAnchorsPerCell[l] * 3, kClassOutput[l]);
        }
    }

    std::vector<Anchor> ShippedAnchors() const {
        const nn::Tensor& t = l_.Weight("Output/extra_dim", {1, kShippedAnchors, 4});
        std::vector<Anchor> out(kShippedAnchors);
        for (std::size_t i = 0; i < out.size(); ++i)
            for (std::size_t k = 0; k < 4; ++k) out[i][k] = t.data[i * 4 + k];
        return out;
    }

private:
    int Relu6(int x, const std::string& name) {
        cv::dnn::LayerParams lp;
        lp.set("min_value", 0.f);
        lp.set("max_value", 6.f);
        return l_.Add(name + "/relu6", "ReLU6", lp, {x});
    }

    // conv (k x k, SAME) + the folded batch norm's offset, clipped to [0, 6].
    int Pointwise(int x, const std::string& p, int cin, int cout, int k, int stride) {
        const nn::Tensor& f = l_.Weight(p + "/weights", {k, k, cin, cout});
        const nn::Tensor& b = l_.Weight(p + "/convolution_bn_offset", {cout});
        const std::vector<float> ones(static_cast<std::size_t>(cout), 1.0f);
        return Relu6(l_.Conv(x, p, f, cin, cout, k, stride, true, ones, b.data), p);
    }

    // depthwise 3x3 (SAME) + batch norm (folded: scale gamma / sqrt(var + eps), offset
    // beta - mean * scale), clipped to [0, 6].
    int Depthwise(int x, const std::string& p, int c, int stride) {
        const nn::Tensor& f = l_.Weight(p + "/depthwise_weights", {3, 3, c, 1});
        const nn::Tensor& gamma = l_.Weight(p + "/BatchNorm/gamma", {c});
        const nn::Tensor& beta = l_.Weight(p + "/BatchNorm/beta", {c});
        const nn::Tensor& mean = l_.Weight(p + "/BatchNorm/moving_mean", {c});
        const nn::Tensor& var = l_.Weight(p + "/BatchNorm/moving_variance", {c});
        constexpr float kEpsilon = 0.0010000000474974513f;  // face-api's
        std::vector<float> scale(static_cast<std::size_t>(c)), bias(static_cast<std::size_t>(c));
        for (std::size_t i = 0; i < scale.size(); ++i) {
            if (!(var.data[i] + kEpsilon > 0)) PERCEPT_THROW("{}: a negative batch-norm variance in {}", what(), p);
            scale[i] = gamma.data[i] / std::sqrt(var.data[i] + kEpsilon);
            bias[i] = beta.data[i] - mean.data[i] * scale[i];
        }
        return Relu6(l_.Conv(x, p, f, c, c, 3, stride, true, scale, bias, true), p);
    }

    void Predictor(int x, const std::string& p, int cin, int cout, const char* name) {
        const nn::Tensor& f = l_.Weight(p + "/weights", {1, 1, cin, cout});
        const nn::Tensor& b = l_.Weight(p + "/biases", {cout});
        const std::vector<float> ones(static_cast<std::size_t>(cout), 1.0f);
        const int id = l_.Conv(x, p, f, cin, cout, 1, 1, true, ones, b.data);
        cv::dnn::LayerParams lp;  // a named identity, so that forward() can ask for it
        l_.Add(name, "Identity", lp, {id});
    }

    const std::string& what() const { return l_.what(); }

    dnn_build::Layers l_;
};

}  // namespace

struct SsdFaceDetector::Impl {
    SsdFaceDetectorConfig config;
    fs::path file;
    cv::dnn::Net net;
    std::vector<Anchor> shipped, anchors;
    std::vector<cv::String> outputs;
};

SsdFaceDetector::SsdFaceDetector(const SsdFaceDetectorConfig& config) : impl_(std::make_unique<Impl>()) {
    auto& c = impl_->config = config;
    PERCEPT_ENSURE(c.input_size >= 64 && c.input_size <= 1024 && c.input_size % 32 == 0,
                   "SSD face detector: input_size must be a multiple of 32 in [64, 1024], got {}", c.input_size);
    PERCEPT_ENSURE(c.min_confidence > 0 && c.min_confidence < 1,
                   "SSD face detector: min_confidence must be in (0, 1), got {}", c.min_confidence);
    PERCEPT_ENSURE(c.iou_threshold > 0 && c.iou_threshold <= 1,
                   "SSD face detector: iou_threshold must be in (0, 1], got {}", c.iou_threshold);
    PERCEPT_ENSURE(c.max_results >= 1, "SSD face detector: max_results must be at least 1, got {}", c.max_results);
    impl_->file = nn::FindModelFile(c.model);
    const auto weights = nn::ReadTfjsWeightsManifest(impl_->file);
    Builder b(weights, impl_->file.string(), impl_->net);
    b.Build();
    impl_->shipped = b.ShippedAnchors();
    impl_->anchors = c.input_size == kShippedInput ? impl_->shipped : SsdAnchors(c.input_size, impl_->shipped);
    for (int l = 0; l < kLayers; ++l) impl_->outputs.push_back(kBoxOutput[l]);
    for (int l = 0; l < kLayers; ++l) impl_->outputs.push_back(kClassOutput[l]);
    impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

SsdFaceDetector::SsdFaceDetector(SsdFaceDetector&&) noexcept = default;
SsdFaceDetector& SsdFaceDetector::operator=(SsdFaceDetector&&) noexcept = default;
SsdFaceDetector::~SsdFaceDetector() = default;

const std::vector<std::array<float, 4>>& SsdFaceDetector::anchors() const { return impl_->anchors; }
const std::vector<std::array<float, 4>>& SsdFaceDetector::shipped_anchors() const { return impl_->shipped; }
const SsdFaceDetectorConfig& SsdFaceDetector::config() const { return impl_->config; }
const fs::path& SsdFaceDetector::model_file() const { return impl_->file; }

namespace {
struct Window {
    int x0 = 0, y0 = 0, w = 0, h = 0;
};
Window Clip(const ColorImage& image, const std::optional<PixelBox>& region) {
    Window win{0, 0, image.width(), image.height()};
    if (region) {
        win.x0 = std::clamp(region->x, 0, image.width());
        win.y0 = std::clamp(region->y, 0, image.height());
        win.w = std::clamp(region->x + region->width, win.x0, image.width()) - win.x0;
        win.h = std::clamp(region->y + region->height, win.y0, image.height()) - win.y0;
    }
    return win;
}
}  // namespace

SsdFaceDetector::Raw SsdFaceDetector::Forward(const ColorImage& image, const std::optional<PixelBox>& region) {
    PERCEPT_ENSURE(image.channels() == 3, "SSD face detector: the image must be RGB, got {} channels", image.channels());
    const Window win = Clip(image, region);
    Raw raw;
    if (win.w < 1 || win.h < 1) return raw;
    const int n = impl_->config.input_size;
    cv::Mat blob({1, 3, n, n}, CV_32F);
    constexpr float kSub[3] = {127.5f, 127.5f, 127.5f};
    dnn_build::SquareResizeInto(image, win.x0, win.y0, win.w, win.h, false, n, kSub, 127.5f, blob.ptr<float>());
    impl_->net.setInput(blob);
    std::vector<cv::Mat> outs;
    impl_->net.forward(outs, impl_->outputs);
    const auto grids = Grids(n);
    const auto& anchors = impl_->anchors;
    raw.scores.reserve(anchors.size());
    raw.boxes.reserve(anchors.size());
    for (int l = 0; l < kLayers; ++l) {
        const cv::Mat& box = outs[static_cast<std::size_t>(l)];
        const cv::Mat& cls = outs[static_cast<std::size_t>(kLayers + l)];
        const int g = grids[static_cast<std::size_t>(l)], a_n = kAnchorsPerCell[l];
        PERCEPT_ENSURE(box.dims == 4 && box.size[1] == 4 * a_n && box.size[2] == g && box.size[3] == g &&
                           cls.dims == 4 && cls.size[1] == 3 * a_n && cls.size[2] == g && cls.size[3] == g,
                       "{}: predictor {} gave an unexpected shape", impl_->file.string(), l);
        const float* pb = box.ptr<float>();
        const float* pc = cls.ptr<float>();
        const std::size_t plane = static_cast<std::size_t>(g) * g;
        for (int y = 0; y < g; ++y)
            for (int x = 0; x < g; ++x)
                for (int a = 0; a < a_n; ++a) {
                    const std::size_t cell = static_cast<std::size_t>(y) * g + x;
                    const Anchor& an = anchors[raw.boxes.size()];
                    auto box_at = [&](int k) { return pb[static_cast<std::size_t>(a * 4 + k) * plane + cell]; };
                    const float ha = an[2] - an[0], wa = an[3] - an[1];
                    const float cy = an[0] + 0.5f * ha, cx = an[1] + 0.5f * wa;
                    const float yc = box_at(0) / 10.f * ha + cy, xc = box_at(1) / 10.f * wa + cx;
                    const float hh = std::exp(box_at(2) / 5.f) * ha * 0.5f, hw = std::exp(box_at(3) / 5.f) * wa * 0.5f;
                    raw.boxes.push_back({yc - hh, xc - hw, yc + hh, xc + hw});
                    const float logit = pc[static_cast<std::size_t>(a * 3 + 1) * plane + cell];
                    raw.scores.push_back(1.f / (1.f + std::exp(-logit)));
                }
    }
    PERCEPT_ENSURE(raw.boxes.size() == anchors.size(), "{}: {} outputs for {} anchors", impl_->file.string(),
                   raw.boxes.size(), anchors.size());
    return raw;
}

std::vector<SsdFace> SsdFaceDetector::Detect(const ColorImage& image, const std::optional<PixelBox>& region) {
    const Window win = Clip(image, region);
    std::vector<SsdFace> out;
    if (win.w < 8 || win.h < 8) return out;
    const Raw raw = Forward(image, region);
    const auto& c = impl_->config;
    // face-api's greedy suppression: by score, dropping a box that overlaps a kept one by more
    // than the threshold.
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < raw.scores.size(); ++i)
        if (raw.scores[i] > c.min_confidence && std::isfinite(raw.scores[i])) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return raw.scores[a] > raw.scores[b]; });
    std::vector<std::size_t> kept;
    for (std::size_t i : order) {
        if (kept.size() >= static_cast<std::size_t>(c.max_results)) break;
        bool suppressed = false;
        for (std::size_t k : kept) suppressed = suppressed || Iou(raw.boxes[i], raw.boxes[k]) > c.iou_threshold;
        if (!suppressed) kept.push_back(i);
    }
    // Relative to the padded square -> pixels of the window, as face-api's locateFaces.
    const int n = c.input_size;
    const double side = std::max(win.w, win.h), s = n / side;
    const double pad_x = n / std::round(win.w * s), pad_y = n / std::round(win.h * s);
    for (std::size_t i : kept) {
        const Anchor& b = raw.boxes[i];
        const double top = std::max(0.f, b[0]) * pad_y * win.h, bottom = std::min(1.f, b[2]) * pad_y * win.h;
        const double left = std::max(0.f, b[1]) * pad_x * win.w, right = std::min(1.f, b[3]) * pad_x * win.w;
        if (!(right > left && bottom > top)) continue;
        out.push_back({left + win.x0, top + win.y0, right - left, bottom - top, raw.scores[i]});
    }
    return out;
}

}  // namespace percept::reid
