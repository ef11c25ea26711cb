#include "percept/reid/FaceEmbedder.hpp"

#include "percept/core/Error.hpp"
#include "percept/reid/DnnBuild.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/nn/Tensor.hpp"
#include "percept/nn/TfjsGraph.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include <cmath>
#include <map>
#include <utility>

namespace percept::reid {
namespace fs = std::filesystem;

float EmbeddingDistance(const FaceEmbedding& a, const FaceEmbedding& b) {
    double s = 0;
    for (int i = 0; i < kEmbeddingSize; ++i) {
        const double d = double(a[static_cast<std::size_t>(i)]) - double(b[static_cast<std::size_t>(i)]);
        s += d * d;
    }
    return static_cast<float>(std::sqrt(s));
}

namespace {

constexpr float kMeanRgb[3] = {122.782f, 117.001f, 104.298f};

// Builds face-api's FaceRecognitionNet in a cv::dnn::Net from the named weights.
class Builder {
public:
    Builder(const std::map<std::string, nn::Tensor>& w, const std::string& what, cv::dnn::Net& net)
        : l_(w, what, "face recognition", net) {}

    // Returns the id of the last layer (the 128-D output).
    int Build() {
        int x = 0;  // the network input
        x = ConvLayer(x, "conv32_down", 3, 32, 7, 2, false, true);
        x = Pool("pool", "max", 3, x);
        for (const char* b : {"conv32_1", "conv32_2", "conv32_3"}) x = Residual(x, b, 32);
        x = ResidualDown(x, "conv64_down", 32, 64, 35);
        for (const char* b : {"conv64_1", "conv64_2", "conv64_3"}) x = Residual(x, b, 64);
        x = ResidualDown(x, "conv128_down", 64, 128, 17);
        for (const char* b : {"conv128_1", "conv128_2"}) x = Residual(x, b, 128);
        x = ResidualDown(x, "conv256_down", 128, 256, 8);
        for (const char* b : {"conv256_1", "conv256_2"}) x = Residual(x, b, 256);
        x = ResidualDown(x, "conv256_down_out", 256, 256, 4);
        {
            cv::dnn::LayerParams lp;
            lp.set("pool", "ave");
            lp.set("global_pooling", true);
            x = l_.Add("global_avg", "Pooling", lp, {x});
        }
        const nn::Tensor& fc = l_.Weight("fc", {256, kEmbeddingSize});
        cv::Mat m(kEmbeddingSize, 256, CV_32F);  // InnerProduct: out x in
        for (int i = 0; i < 256; ++i)
            for (int o = 0; o < kEmbeddingSize; ++o)
                m.at<float>(o, i) = fc.data[static_cast<std::size_t>(i) * kEmbeddingSize + static_cast<std::size_t>(o)];
        cv::dnn::LayerParams lp;
        lp.set("num_output", kEmbeddingSize);
        lp.set("bias_term", false);
        lp.set("axis", 1);
        lp.blobs.push_back(m);
        return l_.Add("fc", "InnerProduct", lp, {x});
    }

private:
    // conv (k x k, stride, VALID when strided else SAME) + bias, then the per-channel scale
    // folded into the conv: (W x + b) s + t = (s W) x + (s b + t); ReLU when asked.
    int ConvLayer(int x, const std::string& p, int cin, int cout, int k, int stride, bool same, bool relu) {
        const nn::Tensor& f = l_.Weight(p + "/conv/filters", {k, k, cin, cout});
        const nn::Tensor& b = l_.Weight(p + "/conv/bias", {cout});
        const nn::Tensor& s = l_.Weight(p + "/scale/weights", {cout});
        const nn::Tensor& t = l_.Weight(p + "/scale/biases", {cout});
        std::vector<float> bias(static_cast<std::size_t>(cout));
        for (std::size_t o = 0; o < bias.size(); ++o) bias[o] = b.data[o] * s.data[o] + t.data[o];
        int id = l_.Conv(x, p + "/conv", f, cin, cout, k, stride, same, s.data, bias);
        if (relu) {
            cv::dnn::LayerParams r;
            id = l_.Add(p + "/relu", "ReLU", r, {id});
        }
        return id;
    }

    // A k x k pooling with stride 2 and no padding (TF's VALID).
    int Pool(const std::string& name, const char* kind, int k, int x) {
        cv::dnn::LayerParams lp;
        lp.set("pool", kind);
        lp.set("kernel_h", k);
        lp.set("kernel_w", k);
        lp.set("stride_h", 2);
        lp.set("stride_w", 2);
        lp.set("pad_mode", "VALID");
        lp.set("ave_pool_padded_area", false);  // TF averages the cells inside the input only
        return l_.Add(name, "Pooling", lp, {x});
    }

    int SumRelu(const std::string& p, int a, int b) {
        cv::dnn::LayerParams lp;
        lp.set("operation", "sum");
        const int sum = l_.Add(p + "/add", "Eltwise", lp, {a, b});
        cv::dnn::LayerParams r;
        return l_.Add(p + "/out", "ReLU", r, {sum});
    }

    int Residual(int x, const std::string& p, int c) {
        const int a = ConvLayer(x, p + "/conv1", c, c, 3, 1, true, true);
        const int b = ConvLayer(a, p + "/conv2", c, c, 3, 1, true, false);
        return SumRelu(p, b, x);
    }

    // `size`: the input's height and width (square), to know whether the strided conv's output
    // needs the extra zero row and column.
    int ResidualDown(int x, const std::string& p, int cin, int cout, int size) {
        int out = ConvLayer(x, p + "/conv1", cin, cout, 3, 2, false, true);
        out = ConvLayer(out, p + "/conv2", cout, cout, 3, 1, true, false);
        const int conv_size = (size - 3) / 2 + 1, pool_size = (size - 2) / 2 + 1;
        if (conv_size != pool_size) {
            PERCEPT_ENSURE(pool_size == conv_size + 1, "face net: unexpected sizes {} and {}", conv_size, pool_size);
            cv::dnn::LayerParams lp;
            const int pads[8] = {0, 0, 0, 0, 0, 1, 0, 1};  // NCHW: one zero row at the bottom, one column at the right
            lp.set("paddings", cv::dnn::DictValue::arrayInt(pads, 8));
            lp.set("value", 0.f);
            out = l_.Add(p + "/pad", "Padding", lp, {out});
        }
        int shortcut = Pool(p + "/pool", "ave", 2, x);
        if (cout != cin) {
            // The pooled input followed by zero channels: a 1x1 conv with [I | 0] weights.
            cv::Mat eye({cout, cin, 1, 1}, CV_32F, cv::Scalar(0));
            for (int c = 0; c < cin; ++c) eye.ptr<float>()[static_cast<std::size_t>(c) * cin + c] = 1.0f;
            cv::dnn::LayerParams lp;
            lp.set("kernel_h", 1);
            lp.set("kernel_w", 1);
            lp.set("num_output", cout);
            lp.set("bias_term", false);
            lp.blobs.push_back(eye);
            shortcut = l_.Add(p + "/zero_channels", "Convolution", lp, {shortcut});
        }
        return SumRelu(p, out, shortcut);
    }

    dnn_build::Layers l_;
};

// The network input of one chip written to `out` (3 x 150 x 150 floats, planar RGB), padded
// to a centred square as face-api's padToSquare(true).
void PreprocessInto(const ColorImage& chip, float* out) {
    dnn_build::SquareResizeInto(chip, 0, 0, chip.width(), chip.height(), true, kFaceChipSize, kMeanRgb, 255.0f, out);
}

}  // namespace

struct FaceEmbedder::Impl {
    fs::path file;
    cv::dnn::Net net;
};

FaceEmbedder::FaceEmbedder(const FaceEmbedderConfig& config) : impl_(std::make_unique<Impl>()) {
    impl_->file = nn::FindModelFile(config.model);
    const auto weights = nn::ReadTfjsWeightsManifest(impl_->file);
    Builder(weights, impl_->file.string(), impl_->net).Build();
    impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
    impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
    if (config.threads > 0) cv::setNumThreads(config.threads);
}

FaceEmbedder::FaceEmbedder(FaceEmbedder&&) noexcept = default;
FaceEmbedder& FaceEmbedder::operator=(FaceEmbedder&&) noexcept = default;
FaceEmbedder::~FaceEmbedder() = default;

const fs::path& FaceEmbedder::model_file() const { return impl_->file; }

std::vector<float> FaceEmbedder::Preprocess(const ColorImage& chip) {
    std::vector<float> out(static_cast<std::size_t>(3) * kFaceChipSize * kFaceChipSize);
    PreprocessInto(chip, out.data());
    return out;
}

std::vector<FaceEmbedding> FaceEmbedder::Embed(const std::vector<const ColorImage*>& chips) {
    if (chips.empty()) return {};
    constexpr int n = kFaceChipSize;
    const int count = static_cast<int>(chips.size());
    cv::Mat blob({count, 3, n, n}, CV_32F);
    for (int i = 0; i < count; ++i) PreprocessInto(*chips[static_cast<std::size_t>(i)], blob.ptr<float>(i));
    impl_->net.setInput(blob);
    const cv::Mat out = impl_->net.forward();
    PERCEPT_ENSURE(out.total() == static_cast<std::size_t>(count) * kEmbeddingSize,
                   "{}: the network gave {} values for {} faces", impl_->file.string(), out.total(), count);
    std::vector<FaceEmbedding> result(chips.size());
    const float* p = out.ptr<float>();
    for (int i = 0; i < count; ++i)
        for (int k = 0; k < kEmbeddingSize; ++k) {
            const float v = p[static_cast<std::size_t>(i) * kEmbeddingSize + static_cast<std::size_t>(k)];
            PERCEPT_ENSURE(std::isfinite(v), "{}: the network gave a non-finite descriptor", impl_->file.string());
            result[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] = v;
        }
    return result;
}

FaceEmbedding FaceEmbedder::Embed(const ColorImage& chip) { return Embed(std::vector<const ColorImage*>{&chip}).front(); }

}  // namespace percept::reid
