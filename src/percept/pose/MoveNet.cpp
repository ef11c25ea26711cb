// MoveNet MultiPose: the heads from OpenCV DNN, decoded as the model's TF.js graph does.
#include "percept/pose/MoveNet.hpp"

#include "percept/core/Error.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/nn/Network.hpp"
#include "percept/nn/TfjsGraph.hpp"
#include "percept/pose/PoseNet.hpp"  // PoseOks / SuppressDuplicatePoses

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace percept::pose {
namespace {

constexpr int kPeople = 6;                        // the model's top-k
constexpr int kKeypoints = 17;
constexpr int kCenterPool = 5;                    // the centre NMS window
constexpr float kPeakTolerance = 1.0132789611816406e-06f;  // |c − maxpool(c)| below: a local maximum
constexpr float kSpread = 0.300048828125f;        // the distance weighting, x min(H, W) (float16 0.3)
constexpr float kKeypointFloor = 0.126953125f;    // keypoints above count in the person score (float16 0.127)
constexpr int kStride = 4;

float Sigmoid(float v) { return 1.f / (1.f + std::exp(-v)); }

// Value of channel c at cell (y, x) of an NHWC tensor with batch 1.
struct Grid {
    const nn::Tensor& t;
    int h, w, c;
    explicit Grid(const nn::Tensor& tensor, int channels, const char* what) : t(tensor) {
        PERCEPT_ENSURE(t.shape.size() == 4 && t.shape[0] == 1 && t.shape[3] == channels,
                       "MoveNet head '{}' must be 1xHxWx{}, got {}", what, channels, t.ShapeString());
        h = t.shape[1], w = t.shape[2], c = channels;
    }
    float operator()(int y, int x, int ch) const {
        return t.data[(static_cast<std::size_t>(y) * w + x) * c + ch];
    }
};

}  // namespace

std::vector<MoveNetDetection> DecodeMoveNet(const MoveNetOutputs& out) {
    const Grid center(out.center, 1, "center"), scale(out.box_scale, 2, "box_scale"),
        boff(out.box_offset, 2, "box_offset"), heat(out.keypoint_heatmap, kKeypoints, "keypoint_heatmap"),
        reg(out.keypoint_regress, 2 * kKeypoints, "keypoint_regress"),
        koff(out.keypoint_offset, 2 * kKeypoints, "keypoint_offset");
    const int H = center.h, W = center.w;
    for (const Grid* g : {&scale, &boff, &heat, &reg, &koff})
        PERCEPT_ENSURE(g->h == H && g->w == W, "MoveNet heads must share one grid ({}x{})", H, W);
    PERCEPT_ENSURE(H > 0 && W > 0, "MoveNet heads are empty");

    // 1. Centres: sigmoid, kept where they equal the 5 x 5 maximum (SAME padding), top 6.
    std::vector<float> c(static_cast<std::size_t>(H) * W), peaks(c.size());
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) c[static_cast<std::size_t>(y) * W + x] = Sigmoid(center(y, x, 0));
    const int r = kCenterPool / 2;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            float m = -1;
            for (int yy = std::max(0, y - r); yy <= std::min(H - 1, y + r); ++yy)
                for (int xx = std::max(0, x - r); xx <= std::min(W - 1, x + r); ++xx)
                    m = std::max(m, c[static_cast<std::size_t>(yy) * W + xx]);
            const float v = c[static_cast<std::size_t>(y) * W + x];
            peaks[static_cast<std::size_t>(y) * W + x] = std::abs(v - m) < kPeakTolerance ? v : 0.f;
        }
    std::vector<int> order(peaks.size());
    std::iota(order.begin(), order.end(), 0);
    const int k = std::min<int>(kPeople, static_cast<int>(order.size()));
    std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
        return peaks[static_cast<std::size_t>(a)] > peaks[static_cast<std::size_t>(b)] ||
               (peaks[static_cast<std::size_t>(a)] == peaks[static_cast<std::size_t>(b)] && a < b);
    });

    // 2. Boxes (cells, clipped to the grid) and regressed keypoints per centre.
    struct Person {
        int cy, cx;
        float center_score;
        float box[4];  // ymin, xmin, ymax, xmax in cells
        float ry[kKeypoints], rx[kKeypoints];
    };
    std::vector<Person> people(static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) {
        Person& p = people[static_cast<std::size_t>(i)];
        const int idx = order[static_cast<std::size_t>(i)];
        p.cy = idx / W, p.cx = idx % W;
        p.center_score = peaks[static_cast<std::size_t>(idx)];
        const float bh = std::max(0.f, scale(p.cy, p.cx, 0)), bw = std::max(0.f, scale(p.cy, p.cx, 1));
        const float by = float(p.cy) + boff(p.cy, p.cx, 0), bx = float(p.cx) + boff(p.cy, p.cx, 1);
        p.box[0] = std::clamp(by - 0.5f * bh, 0.f, float(H));
        p.box[1] = std::clamp(bx - 0.5f * bw, 0.f, float(W));
        p.box[2] = std::clamp(by + 0.5f * bh, 0.f, float(H));
        p.box[3] = std::clamp(bx + 0.5f * bw, 0.f, float(W));
        for (int j = 0; j < kKeypoints; ++j) {
            p.ry[j] = float(p.cy) + reg(p.cy, p.cx, 2 * j);
            p.rx[j] = float(p.cx) + reg(p.cy, p.cx, 2 * j + 1);
        }
    }

    // 3. Per person and keypoint, the weighted heatmap inside the box; its argmax (first in
    // row-major order) is the keypoint's cell, the strongest weighted value over all people at
    // that cell its score.
    const float spread = float(std::min(H, W)) * kSpread;
    const std::size_t cells = static_cast<std::size_t>(H) * W;
    std::vector<float> weighted(static_cast<std::size_t>(k) * kKeypoints * cells);
    auto at = [&](int i, int j, std::size_t cell) -> float& {
        return weighted[(static_cast<std::size_t>(i) * kKeypoints + j) * cells + cell];
    };
    for (int i = 0; i < k; ++i) {
        const Person& p = people[static_cast<std::size_t>(i)];
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const bool inside = float(y) >= p.box[0] && float(y) < p.box[2] && float(x) >= p.box[1] &&
                                    float(x) < p.box[3];
                const std::size_t cell = static_cast<std::size_t>(y) * W + x;
                for (int j = 0; j < kKeypoints; ++j) {
                    if (!inside) {
                        at(i, j, cell) = 0.f;
                        continue;
                    }
                    const float dy = float(y) - p.ry[j], dx = float(x) - p.rx[j];
                    at(i, j, cell) = Sigmoid(heat(y, x, j)) * std::exp(-(dy * dy + dx * dx) / spread);
                }
            }
    }
    std::vector<MoveNetDetection> dets(static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) {
        const Person& p = people[static_cast<std::size_t>(i)];
        MoveNetDetection& d = dets[static_cast<std::size_t>(i)];
        float sum = 0;
        int above = 0;
        for (int j = 0; j < kKeypoints; ++j) {
            std::size_t best = 0;
            for (std::size_t cell = 1; cell < cells; ++cell)
                if (at(i, j, cell) > at(i, j, best)) best = cell;
            float s = 0;
            for (int q = 0; q < k; ++q) s = std::max(s, at(q, j, best));
            const int y = static_cast<int>(best / W), x = static_cast<int>(best % W);
            d.y[j] = (float(y) + koff(y, x, 2 * j)) / float(H);
            d.x[j] = (float(x) + koff(y, x, 2 * j + 1)) / float(W);
            d.score[j] = s;
            if (s > kKeypointFloor) sum += s, ++above;
        }
        d.ymin = std::clamp(p.box[0] / float(H), 0.f, 1.f);
        d.xmin = std::clamp(p.box[1] / float(W), 0.f, 1.f);
        d.ymax = std::clamp(p.box[2] / float(H), 0.f, 1.f);
        d.xmax = std::clamp(p.box[3] / float(W), 0.f, 1.f);
        d.person_score = p.center_score * sum / float(std::max(above, 1));
    }
    return dets;
}

struct MoveNetEstimator::Impl {
    nn::Network net;
    std::vector<std::string> heads;
    cv::Mat input;
    nn::Tensor planar;
};

namespace {
// The heads by the name of the block that computes them (the model's own names).
constexpr const char* kHeads[6] = {"center_0/", "box_scale_0/", "box_offset_0/",
                                   "kpt_heatmap_0/", "kpt_regress_0/", "kpt_offset_0/"};
}  // namespace

MoveNetEstimator::MoveNetEstimator(MoveNetConfig config) : config_(std::move(config)) {
    PERCEPT_ENSURE(config_.input_size >= 32 && config_.input_size % 32 == 0,
                   "MoveNet input size {} is invalid: it must be a positive multiple of 32 (256 recommended)",
                   config_.input_size);
    const auto path = nn::FindModelFile(config_.model);
    // The heads are the BiasAdd of each head block's last convolution.
    const nn::TfjsGraph graph = nn::ReadTfjsGraph(path);
    std::vector<std::string> heads;
    for (const char* h : kHeads) {
        std::string found;
        for (const auto& n : graph.nodes)
            if (n.name.find(h) != std::string::npos && n.op == "_FusedConv2D" &&
                n.name.size() > 8 && n.name.compare(n.name.size() - 8, 8, "/BiasAdd") == 0)
                found = n.name;  // the last one of the block
        if (found.empty()) PERCEPT_THROW("{} is not a MoveNet MultiPose model: no '{}' head", path.string(), h);
        heads.push_back(found);
    }
    nn::NetworkConfig nc;
    nc.threads = config_.threads;
    nc.outputs = heads;
    impl_ = std::make_unique<Impl>(Impl{nn::Network::FromTfjsGraph(graph, path.string(), nc), heads, {}, {}});
}

MoveNetEstimator::~MoveNetEstimator() = default;

MoveNetEstimator::Placement MoveNetEstimator::PlacementFor(int width, int height) const {
    Placement p;
    p.scale = double(config_.input_size) / std::max(width, height);
    auto up32 = [](double v) { return std::max(32, static_cast<int>(std::ceil(v / 32.0)) * 32); };
    p.width = up32(std::round(width * p.scale));
    p.height = up32(std::round(height * p.scale));
    return p;
}

MoveNetOutputs MoveNetEstimator::Forward(const ColorImage& rgb) {
    PERCEPT_ENSURE(!rgb.empty() && rgb.channels() == 3, "MoveNet needs a non-empty RGB image, got {}x{}x{}",
                   rgb.width(), rgb.height(), rgb.channels());
    const cv::Mat src(rgb.height(), rgb.width(), CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
    const Placement pl = PlacementFor(rgb.width(), rgb.height());
    const int w = std::clamp(static_cast<int>(std::lround(rgb.width() * pl.scale)), 1, pl.width);
    const int h = std::clamp(static_cast<int>(std::lround(rgb.height() * pl.scale)), 1, pl.height);
    impl_->input.create(pl.height, pl.width, CV_8UC3);
    impl_->input.setTo(cv::Scalar::all(0));
    cv::Mat roi = impl_->input(cv::Rect(0, 0, w, h));
    cv::resize(src, roi, cv::Size(w, h), 0, 0, cv::INTER_LINEAR);
    // The model takes the image's integers (0..255, RGB) and normalizes them itself.
    nn::Tensor& in = impl_->planar;
    in.shape = {1, 3, pl.height, pl.width};
    const std::size_t plane = static_cast<std::size_t>(pl.height) * pl.width;
    in.data.resize(3 * plane);
    for (int y = 0; y < pl.height; ++y) {
        const std::uint8_t* row = impl_->input.ptr<std::uint8_t>(y);
        float* r = in.data.data() + static_cast<std::size_t>(y) * pl.width;
        for (int x = 0; x < pl.width; ++x) {
            r[x] = row[3 * x];
            r[x + plane] = row[3 * x + 1];
            r[x + 2 * plane] = row[3 * x + 2];
        }
    }
    auto outs = impl_->net.ForwardNchw(in, impl_->heads);
    return {std::move(outs[0]), std::move(outs[1]), std::move(outs[2]),
            std::move(outs[3]), std::move(outs[4]), std::move(outs[5])};
}

std::vector<Skeleton2D> MoveNetEstimator::Estimate(const ColorImage& rgb) {
    const Placement pl = PlacementFor(rgb.width(), rgb.height());
    std::vector<Skeleton2D> poses;
    for (const MoveNetDetection& d : DecodeMoveNet(Forward(rgb))) {
        if (d.person_score < config_.pose_score_threshold) continue;
        Skeleton2D s;
        s.score = d.person_score;
        for (int j = 0; j < kKeypoints; ++j) {
            Joint2D& q = s.joints[static_cast<std::size_t>(j)];
            // Normalized input coordinates -> input pixels -> image pixels (pixel centres).
            q.pixel = {d.x[j] * pl.width / pl.scale - 0.5, d.y[j] * pl.height / pl.scale - 0.5};
            q.score = d.score[j];
            q.valid = d.score[j] >= config_.keypoint_score_threshold && q.pixel.x() >= -0.5 &&
                      q.pixel.y() >= -0.5 && q.pixel.x() <= rgb.width() - 0.5 && q.pixel.y() <= rgb.height() - 0.5;
        }
        s.DeriveChest();
        poses.push_back(s);
    }
    std::stable_sort(poses.begin(), poses.end(), [](const Skeleton2D& a, const Skeleton2D& b) { return a.score > b.score; });
    return SuppressDuplicatePoses(std::move(poses), config_.duplicate_oks);
}

}  // namespace percept::pose
