#include "percept/pose/PoseNet.hpp"

#include "percept/core/Error.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/nn/Network.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace percept::pose {
namespace {

constexpr int kNumKeypoints = 17;
constexpr int kNumEdges = 16;

// PoseNet's kinematic tree over the COCO keypoints: (parent, child).
constexpr int kEdges[kNumEdges][2] = {
    {0, 1}, {1, 3}, {0, 2}, {2, 4}, {0, 5}, {5, 7}, {7, 9}, {5, 11},
    {11, 13}, {13, 15}, {0, 6}, {6, 8}, {8, 10}, {6, 12}, {12, 14}, {14, 16}};

struct Cells {
    const nn::Tensor& t;
    int h, w, c;
    explicit Cells(const nn::Tensor& tensor)
        : t(tensor), h(tensor.shape[1]), w(tensor.shape[2]), c(tensor.shape[3]) {}
    float At(int y, int x, int k) const {
        return t.data[(static_cast<std::size_t>(y) * w + x) * c + k];
    }
};

struct Keypoint {
    double y = 0, x = 0;
    float score = 0;
    bool set = false;
};

struct Seed {
    float score;
    int y, x, k;
};

float Sigmoid(float v) { return 1.f / (1.f + std::exp(-v)); }

class Decoder {
public:
    Decoder(const PoseNetOutputs& o, const PoseNetConfig& c)
        : off_(o.offsets), fwd_(o.fwd), bwd_(o.bwd), stride_(o.output_stride), cfg_(c) {
        const Cells heat(o.heatmap);
        h_ = heat.h;
        w_ = heat.w;
        scores_.resize(static_cast<std::size_t>(h_) * w_ * kNumKeypoints);
        for (int y = 0; y < h_; ++y)
            for (int x = 0; x < w_; ++x)
                for (int k = 0; k < kNumKeypoints; ++k) Score(y, x, k) = Sigmoid(heat.At(y, x, k));
    }

    std::vector<Skeleton2D> Run() {
        std::vector<Seed> seeds = Seeds();
        std::sort(seeds.begin(), seeds.end(), [](const Seed& a, const Seed& b) { return a.score > b.score; });
        const double sq_nms = double(cfg_.nms_radius_px) * cfg_.nms_radius_px;
        std::vector<std::array<Keypoint, kNumKeypoints>> poses;
        std::vector<float> pose_scores;
        for (const Seed& s : seeds) {
            if (static_cast<int>(poses.size()) >= cfg_.max_poses) break;
            Keypoint root;
            root.y = s.y * stride_ + off_.At(s.y, s.x, s.k);
            root.x = s.x * stride_ + off_.At(s.y, s.x, s.k + kNumKeypoints);
            root.score = s.score;
            root.set = true;
            if (NearExisting(poses, sq_nms, root, s.k)) continue;
            auto kps = DecodePose(root, s.k);
            float total = 0;
            for (int k = 0; k < kNumKeypoints; ++k)
                if (!NearExisting(poses, sq_nms, kps[k], k)) total += kps[k].score;
            poses.push_back(kps);
            pose_scores.push_back(total / kNumKeypoints);
        }
        std::vector<Skeleton2D> out;
        for (std::size_t i = 0; i < poses.size(); ++i) {
            Skeleton2D sk;
            sk.score = pose_scores[i];
            for (int k = 0; k < kNumKeypoints; ++k) {
                Joint2D& j = sk.joints[k];
                j.pixel = {poses[i][k].x, poses[i][k].y};
                j.score = poses[i][k].score;
                j.valid = poses[i][k].set && j.score >= cfg_.keypoint_score_threshold;
            }
            sk.DeriveChest();
            out.push_back(sk);
        }
        return out;
    }

private:
    float& Score(int y, int x, int k) { return scores_[(static_cast<std::size_t>(y) * w_ + x) * kNumKeypoints + k]; }
    float Score(int y, int x, int k) const {
        return scores_[(static_cast<std::size_t>(y) * w_ + x) * kNumKeypoints + k];
    }

    std::vector<Seed> Seeds() const {
        std::vector<Seed> seeds;
        const int r = cfg_.local_maximum_radius;
        for (int y = 0; y < h_; ++y)
            for (int x = 0; x < w_; ++x)
                for (int k = 0; k < kNumKeypoints; ++k) {
                    const float s = Score(y, x, k);
                    if (s < cfg_.part_score_threshold) continue;
                    bool is_max = true;
                    for (int yy = std::max(0, y - r); yy <= std::min(h_ - 1, y + r) && is_max; ++yy)
                        for (int xx = std::max(0, x - r); xx <= std::min(w_ - 1, x + r); ++xx)
                            if (Score(yy, xx, k) > s) {
                                is_max = false;
                                break;
                            }
                    if (is_max) seeds.push_back({s, y, x, k});
                }
        return seeds;
    }

    static bool NearExisting(const std::vector<std::array<Keypoint, kNumKeypoints>>& poses,
                             double sq_radius, const Keypoint& p, int k) {
        for (const auto& pose : poses) {
            const double dy = pose[k].y - p.y, dx = pose[k].x - p.x;
            if (dy * dy + dx * dx <= sq_radius) return true;
        }
        return false;
    }

    std::pair<int, int> NearCell(double y, double x) const {
        const int cy = std::clamp(static_cast<int>(std::lround(y / stride_)), 0, h_ - 1);
        const int cx = std::clamp(static_cast<int>(std::lround(x / stride_)), 0, w_ - 1);
        return {cy, cx};
    }

    Keypoint Traverse(int edge, const Keypoint& source, int target, const Cells& disp) const {
        auto [sy, sx] = NearCell(source.y, source.x);
        Keypoint t;
        t.y = source.y + disp.At(sy, sx, edge);
        t.x = source.x + disp.At(sy, sx, edge + kNumEdges);
        for (int i = 0; i < cfg_.refine_steps; ++i) {
            auto [ty, tx] = NearCell(t.y, t.x);
            t.y = ty * stride_ + off_.At(ty, tx, target);
            t.x = tx * stride_ + off_.At(ty, tx, target + kNumKeypoints);
        }
        auto [ty, tx] = NearCell(t.y, t.x);
        t.score = Score(ty, tx, target);
        t.set = true;
        return t;
    }

    std::array<Keypoint, kNumKeypoints> DecodePose(const Keypoint& root, int root_k) const {
        std::array<Keypoint, kNumKeypoints> kps{};
        kps[root_k] = root;
        for (int e = kNumEdges - 1; e >= 0; --e) {  // towards the root (child -> parent)
            const int src = kEdges[e][1], dst = kEdges[e][0];
            if (kps[src].set && !kps[dst].set) kps[dst] = Traverse(e, kps[src], dst, bwd_);
        }
        for (int e = 0; e < kNumEdges; ++e) {  // away from the root (parent -> child)
            const int src = kEdges[e][0], dst = kEdges[e][1];
            if (kps[src].set && !kps[dst].set) kps[dst] = Traverse(e, kps[src], dst, fwd_);
        }
        return kps;
    }

    Cells off_, fwd_, bwd_;
    int stride_;
    const PoseNetConfig& cfg_;
    int h_ = 0, w_ = 0;
    std::vector<float> scores_;
};

void CheckHead(const nn::Tensor& t, int channels, const char* what) {
    PERCEPT_ENSURE(t.shape.size() == 4 && t.shape[0] == 1 && t.shape[3] == channels,
                   "PoseNet {} head must be 1xHxWx{}, got {}", what, channels, t.ShapeString());
}

}  // namespace

std::vector<Skeleton2D> DecodePoseNet(const PoseNetOutputs& out, const PoseNetConfig& config) {
    CheckHead(out.heatmap, kNumKeypoints, "heatmap");
    CheckHead(out.offsets, 2 * kNumKeypoints, "offset");
    CheckHead(out.fwd, 2 * kNumEdges, "forward displacement");
    CheckHead(out.bwd, 2 * kNumEdges, "backward displacement");
    for (const nn::Tensor* t : {&out.offsets, &out.fwd, &out.bwd})
        PERCEPT_ENSURE(t->shape[1] == out.heatmap.shape[1] && t->shape[2] == out.heatmap.shape[2],
                       "PoseNet heads differ in size: {} vs {}", t->ShapeString(), out.heatmap.ShapeString());
    PERCEPT_ENSURE(out.output_stride > 0, "output stride must be positive");
    return Decoder(out, config).Run();
}

double PoseOks(const Skeleton2D& a, const Skeleton2D& b) {
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    int na = 0, nb = 0;
    for (int j = 0; j < kNumCocoJoints; ++j) {
        if (a.joints[j].valid) lo = lo.cwiseMin(a.joints[j].pixel), hi = hi.cwiseMax(a.joints[j].pixel), ++na;
        nb += b.joints[j].valid;
    }
    if (na == 0 || nb == 0) return 0.0;
    const double area = std::max(1.0, (hi - lo).prod());
    double sum = 0;
    for (int j = 0; j < kNumCocoJoints; ++j) {
        if (!a.joints[j].valid || !b.joints[j].valid) continue;
        const double k = 2 * kCocoKeypointSigma[static_cast<std::size_t>(j)];
        sum += std::exp(-(a.joints[j].pixel - b.joints[j].pixel).squaredNorm() / (2 * area * k * k));
    }
    return sum / nb;
}

Skeleton2D Mirrored(const Skeleton2D& pose) {
    Skeleton2D m = pose;
    for (int j = 0; j < kNumJoints; ++j) m.joints[Index(Mirror(static_cast<Joint>(j)))] = pose.joints[j];
    return m;
}

std::vector<Skeleton2D> SuppressDuplicatePoses(std::vector<Skeleton2D> poses, double max_oks) {
    std::stable_sort(poses.begin(), poses.end(),
                     [](const Skeleton2D& a, const Skeleton2D& b) { return a.score > b.score; });
    if (max_oks <= 0) return poses;
    std::vector<Skeleton2D> kept, mirrors;
    for (const auto& p : poses) {
        bool duplicate = false;
        for (std::size_t k = 0; k < kept.size() && !duplicate; ++k)
            duplicate = PoseOks(kept[k], p) > max_oks || PoseOks(mirrors[k], p) > max_oks;
        if (duplicate) continue;
        kept.push_back(p);
        mirrors.push_back(Mirrored(p));
    }
    return kept;
}

struct PoseNetEstimator::Impl {
    nn::Network net;
    std::vector<std::string> heads;  // heatmap, offset, fwd, bwd tensor names
    cv::Mat resized, resized_f;
    nn::Tensor input;
};

PoseNetEstimator::PoseNetEstimator(PoseNetConfig config) : config_(std::move(config)) {
    PERCEPT_ENSURE(!config_.input_sizes.empty(), "PoseNet needs at least one input size");
    for (int s : config_.input_sizes)
        PERCEPT_ENSURE(s >= 33 && (s - 1) % 16 == 0,
                       "PoseNet input size {} is invalid: it must be 16k + 1 (257, 385, 513, ...)", s);
    nn::NetworkConfig nc;
    nc.threads = config_.threads;
    auto net = nn::Network::FromTfjs(nn::FindModelFile(config_.model), nc);
    // The heads are taken by name, not by position: the model lists them as fwd, heatmap, bwd, offset.
    std::map<std::string, std::string> by_kind;
    for (const auto& name : net.Outputs()) {
        for (const char* kind : {"heatmap", "offset", "displacement_fwd", "displacement_bwd"})
            if (name.find(kind) != std::string::npos) by_kind[kind] = name;
    }
    for (const char* kind : {"heatmap", "offset", "displacement_fwd", "displacement_bwd"})
        if (!by_kind.count(kind))
            PERCEPT_THROW("{} is not a PoseNet model: it has no '{}' output", config_.model, kind);
    impl_ = std::make_unique<Impl>(Impl{std::move(net),
                                        {by_kind["heatmap"], by_kind["offset"],
                                         by_kind["displacement_fwd"], by_kind["displacement_bwd"]},
                                        {}, {}, {}});
}

PoseNetEstimator::~PoseNetEstimator() = default;

PoseNetEstimator::Placement PoseNetEstimator::PlacementFor(int width, int height, int size) const {
    Placement p;
    if (!config_.letterbox) {
        p.scale_x = double(size) / width;
        p.scale_y = double(size) / height;
        return p;
    }
    p.scale_x = p.scale_y = double(size) / std::max(width, height);
    p.pad_x = std::floor(0.5 * (size - width * p.scale_x));
    p.pad_y = std::floor(0.5 * (size - height * p.scale_y));
    return p;
}

PoseNetOutputs PoseNetEstimator::Forward(const ColorImage& rgb, int size) {
    PERCEPT_ENSURE(!rgb.empty() && rgb.channels() == 3, "PoseNet needs a non-empty RGB image, got {}x{}x{}",
                   rgb.width(), rgb.height(), rgb.channels());
    const cv::Mat src(rgb.height(), rgb.width(), CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
    const Placement pl = PlacementFor(rgb.width(), rgb.height(), size);
    if (config_.letterbox) {
        const int w = std::clamp(static_cast<int>(std::lround(rgb.width() * pl.scale_x)), 1, size);
        const int h = std::clamp(static_cast<int>(std::lround(rgb.height() * pl.scale_y)), 1, size);
        impl_->resized.create(size, size, CV_8UC3);
        impl_->resized.setTo(cv::Scalar::all(0));
        cv::Mat roi = impl_->resized(cv::Rect(static_cast<int>(pl.pad_x), static_cast<int>(pl.pad_y), w, h));
        cv::resize(src, roi, cv::Size(w, h), 0, 0, cv::INTER_LINEAR);
    } else {
        cv::resize(src, impl_->resized, cv::Size(size, size), 0, 0, cv::INTER_LINEAR);
    }
    // RGB scaled to [-1, 1], planar.
    nn::Tensor& in = impl_->input;
    in.shape = {1, 3, size, size};
    in.data.resize(static_cast<std::size_t>(3) * size * size);
    const std::size_t plane = static_cast<std::size_t>(size) * size;
    for (int y = 0; y < size; ++y) {
        const std::uint8_t* row = impl_->resized.ptr<std::uint8_t>(y);
        float* r = in.data.data() + static_cast<std::size_t>(y) * size;
        for (int x = 0; x < size; ++x) {
            r[x] = row[3 * x] / 127.5f - 1.f;
            r[x + plane] = row[3 * x + 1] / 127.5f - 1.f;
            r[x + 2 * plane] = row[3 * x + 2] / 127.5f - 1.f;
        }
    }
    auto outs = impl_->net.ForwardNchw(in, impl_->heads);
    PoseNetOutputs o;
    o.heatmap = std::move(outs[0]);
    o.offsets = std::move(outs[1]);
    o.fwd = std::move(outs[2]);
    o.bwd = std::move(outs[3]);
    o.output_stride = o.heatmap.shape[1] > 1 ? (size - 1) / (o.heatmap.shape[1] - 1) : 16;
    return o;
}

std::vector<Skeleton2D> PoseNetEstimator::Estimate(const ColorImage& rgb) {
    std::vector<Skeleton2D> all;
    for (int size : config_.input_sizes) {
        const auto outs = Forward(rgb, size);
        const Placement pl = PlacementFor(rgb.width(), rgb.height(), size);
        for (auto p : DecodePoseNet(outs, config_)) {
            if (p.score < config_.pose_score_threshold) continue;
            for (auto& j : p.joints) {
                // Input pixel -> image pixel (pixel-centre convention), undoing the padding.
                j.pixel = {(j.pixel.x() - pl.pad_x + 0.5) / pl.scale_x - 0.5,
                           (j.pixel.y() - pl.pad_y + 0.5) / pl.scale_y - 0.5};
                // Extrapolated past the border (a limb out of the picture): no pixel to look at.
                if (j.pixel.x() < -0.5 || j.pixel.y() < -0.5 || j.pixel.x() > rgb.width() - 0.5 ||
                    j.pixel.y() > rgb.height() - 0.5)
                    j.valid = false;
            }
            p.DeriveChest();
            all.push_back(p);
        }
    }
    return SuppressDuplicatePoses(std::move(all), config_.duplicate_oks);
}

}  // namespace percept::pose
