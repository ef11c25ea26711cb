#include "percept/pose/OpenPose.hpp"

#include "percept/core/Error.hpp"

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace percept::pose {
namespace {

OpenPoseLayout MakeCoco18() {
    OpenPoseLayout l;
    l.name = "COCO_18";
    l.num_parts = 18;  // nose, neck, r/l shoulder..., r/l eye, r/l ear
    l.limbs = {{1, 2}, {1, 5}, {2, 3}, {3, 4}, {5, 6}, {6, 7}, {1, 8}, {8, 9}, {9, 10}, {1, 11},
               {11, 12}, {12, 13}, {1, 0}, {0, 14}, {14, 16}, {0, 15}, {15, 17}, {2, 16}, {5, 17}};
    l.paf = {{12, 13}, {20, 21}, {14, 15}, {16, 17}, {22, 23}, {24, 25}, {0, 1}, {2, 3}, {4, 5}, {6, 7},
             {8, 9}, {10, 11}, {28, 29}, {30, 31}, {34, 35}, {32, 33}, {36, 37}, {18, 19}, {26, 27}};
    l.coco_part = {0, 15, 14, 17, 16, 5, 2, 6, 3, 7, 4, 11, 8, 12, 9, 13, 10};
    return l;
}

OpenPoseLayout MakeBody25() {
    OpenPoseLayout l;
    l.name = "BODY_25";
    l.num_parts = 25;  // COCO's 18 with a mid-hip at 8, and six foot points
    l.limbs = {{1, 8}, {1, 2}, {1, 5}, {2, 3}, {3, 4}, {5, 6}, {6, 7}, {8, 9}, {9, 10},
               {10, 11}, {8, 12}, {12, 13}, {13, 14}, {1, 0}, {0, 15}, {15, 17}, {0, 16},
               {16, 18}, {2, 17}, {5, 18}, {14, 19}, {19, 20}, {14, 21}, {11, 22}, {22, 23}, {11, 24}};
    l.paf = {{0, 1}, {14, 15}, {22, 23}, {16, 17}, {18, 19}, {24, 25}, {26, 27}, {6, 7}, {2, 3},
             {4, 5}, {8, 9}, {10, 11}, {12, 13}, {30, 31}, {32, 33}, {36, 37}, {34, 35},
             {38, 39}, {20, 21}, {28, 29}, {40, 41}, {42, 43}, {44, 45}, {46, 47}, {48, 49}, {50, 51}};
    l.coco_part = {0, 16, 15, 18, 17, 5, 2, 6, 3, 7, 4, 12, 9, 13, 10, 14, 11};
    return l;
}

struct Peak {
    double x, y;
    float score;
    int id;  // index over all peaks
};

struct Connection {
    int a, b;  // peak ids
    float score;
};

// 3x3 local maxima above the threshold, refined to the weighted centroid of the 3x3 window.
std::vector<Peak> FindPeaks(const cv::Mat& map, float threshold, int& next_id) {
    std::vector<Peak> peaks;
    for (int y = 0; y < map.rows; ++y) {
        const float* r = map.ptr<float>(y);
        for (int x = 0; x < map.cols; ++x) {
            const float v = r[x];
            if (v < threshold) continue;
            bool is_max = true;
            double sw = 0, sx = 0, sy = 0;
            for (int dy = -1; dy <= 1 && is_max; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int yy = y + dy, xx = x + dx;
                    if (yy < 0 || xx < 0 || yy >= map.rows || xx >= map.cols) continue;
                    const float u = map.at<float>(yy, xx);
                    if (u > v || (u == v && (dy < 0 || (dy == 0 && dx < 0)))) {
                        is_max = false;
                        break;
                    }
                    const double w = std::max(0.f, u);
                    sw += w, sx += w * xx, sy += w * yy;
                }
            if (is_max) peaks.push_back({sx / sw, sy / sw, v, next_id++});
        }
    }
    return peaks;
}

float Sample(const cv::Mat& m, double x, double y) {
    const int xi = std::clamp(static_cast<int>(std::lround(x)), 0, m.cols - 1);
    const int yi = std::clamp(static_cast<int>(std::lround(y)), 0, m.rows - 1);
    return m.at<float>(yi, xi);
}

}  // namespace

const OpenPoseLayout& Coco18Layout() {
    static const OpenPoseLayout l = MakeCoco18();
    return l;
}

const OpenPoseLayout& Body25Layout() {
    static const OpenPoseLayout l = MakeBody25();
    return l;
}

const OpenPoseLayout& LayoutForChannels(int channels) {
    for (const OpenPoseLayout* l : {&Coco18Layout(), &Body25Layout()})
        if (l->HeatmapChannels() + l->PafChannels() == channels) return *l;
    PERCEPT_THROW("an OpenPose model with {} output channels is not supported (COCO_18 has 57, "
                  "BODY_25 has 78)", channels);
}

std::vector<Skeleton2D> DecodeOpenPose(const float* heatmaps, const float* pafs, int width, int height,
                                       const OpenPoseLayout& layout, const OpenPoseConfig& c,
                                       double scale_x, double scale_y) {
    PERCEPT_ENSURE(width > 0 && height > 0 && heatmaps && pafs, "OpenPose maps must be non-empty");
    const int up = std::max(1, c.upsample);
    const cv::Size big(width * up, height * up);
    auto map_at = [&](const float* base, int channel) {
        const cv::Mat m(height, width, CV_32F,
                        const_cast<float*>(base + static_cast<std::size_t>(channel) * width * height));
        if (up == 1) return m.clone();
        cv::Mat r;
        cv::resize(m, r, big, 0, 0, cv::INTER_CUBIC);
        return r;
    };
    // Peaks per part, in upsampled-map pixels.
    std::vector<std::vector<Peak>> parts(layout.num_parts);
    int next_id = 0;
    for (int p = 0; p < layout.num_parts; ++p) parts[p] = FindPeaks(map_at(heatmaps, p), c.peak_threshold, next_id);
    // Limb candidates: the PAF line integral with OpenPose's distance prior; 0 where it fails.
    PartCandidates cand;
    cand.limb_scores.resize(layout.limbs.size());
    const double max_len = big.height;  // distance prior: half the image height is free
    for (std::size_t k = 0; k < layout.limbs.size(); ++k) {
        const auto& A = parts[layout.limbs[k][0]];
        const auto& B = parts[layout.limbs[k][1]];
        if (A.empty() || B.empty()) continue;
        const cv::Mat px = map_at(pafs, layout.paf[k][0]);
        const cv::Mat py = map_at(pafs, layout.paf[k][1]);
        std::vector<float>& scores = cand.limb_scores[k];
        scores.assign(A.size() * B.size(), 0.f);
        for (std::size_t i = 0; i < A.size(); ++i)
            for (std::size_t j = 0; j < B.size(); ++j) {
                const double dx = B[j].x - A[i].x, dy = B[j].y - A[i].y;
                const double norm = std::hypot(dx, dy);
                if (norm < 1e-6) continue;
                const double ux = dx / norm, uy = dy / norm;
                int above = 0;
                double sum = 0;
                for (int s = 0; s < c.paf_samples; ++s) {
                    const double t = c.paf_samples == 1 ? 0.5 : double(s) / (c.paf_samples - 1);
                    const double x = A[i].x + t * dx, y = A[i].y + t * dy;
                    const double v = Sample(px, x, y) * ux + Sample(py, x, y) * uy;
                    sum += v;
                    if (v > c.paf_threshold) ++above;
                }
                const double prior = sum / c.paf_samples + std::min(0.5 * max_len / norm - 1.0, 0.0);
                if (above > c.min_sample_fraction * c.paf_samples && prior > 0)
                    scores[i * B.size() + j] = static_cast<float>(prior);
            }
    }
    // Upsampled-map pixel -> map pixel -> image pixel (pixel-centre convention).
    const double sx = scale_x / up, sy = scale_y / up;
    cand.parts.resize(layout.num_parts);
    for (int p = 0; p < layout.num_parts; ++p)
        for (const Peak& pk : parts[p])
            cand.parts[p].push_back({Eigen::Vector2d((pk.x + 0.5) * sx - 0.5, (pk.y + 0.5) * sy - 0.5), pk.score});
    return AssembleOpenPose(cand, layout, c);
}

std::vector<Skeleton2D> AssembleOpenPose(const PartCandidates& cand, const OpenPoseLayout& layout,
                                         const OpenPoseConfig& c) {
    PERCEPT_ENSURE(static_cast<int>(cand.parts.size()) == layout.num_parts &&
                       cand.limb_scores.size() == layout.limbs.size(),
                   "{} candidates need {} part lists and {} limb score matrices, not {} and {}", layout.name,
                   layout.num_parts, layout.limbs.size(), cand.parts.size(), cand.limb_scores.size());
    // Every candidate gets an id over all parts.
    std::vector<int> first_id(layout.num_parts + 1, 0);
    for (int p = 0; p < layout.num_parts; ++p)
        first_id[p + 1] = first_id[p] + static_cast<int>(cand.parts[p].size());
    std::vector<float> peak_score(static_cast<std::size_t>(first_id.back()));
    for (int p = 0; p < layout.num_parts; ++p)
        for (std::size_t i = 0; i < cand.parts[p].size(); ++i)
            peak_score[first_id[p] + i] = cand.parts[p][i].score;
    // Greedy bipartite matching limb by limb: the strongest pairs first, each candidate once.
    std::vector<std::vector<Connection>> limbs(layout.limbs.size());
    for (std::size_t k = 0; k < layout.limbs.size(); ++k) {
        const int pa = layout.limbs[k][0], pb = layout.limbs[k][1];
        const std::size_t na = cand.parts[pa].size(), nb = cand.parts[pb].size();
        const auto& scores = cand.limb_scores[k];
        if (na == 0 || nb == 0) continue;
        PERCEPT_ENSURE(scores.size() == na * nb || scores.empty(),
                       "{} limb {} ({}-{}) has {} scores for {}x{} candidates", layout.name, k, pa, pb, scores.size(),
                       na, nb);
        struct Cand { int i, j; float score; };
        std::vector<Cand> cands;
        for (std::size_t i = 0; i < na && !scores.empty(); ++i)
            for (std::size_t j = 0; j < nb; ++j)
                if (const float v = scores[i * nb + j]; v > 0 && std::isfinite(v))
                    cands.push_back({static_cast<int>(i), static_cast<int>(j), v});
        std::stable_sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.score > b.score; });
        std::vector<char> used_a(na, 0), used_b(nb, 0);
        for (const auto& cd : cands) {
            if (used_a[cd.i] || used_b[cd.j]) continue;
            used_a[cd.i] = used_b[cd.j] = 1;
            limbs[k].push_back({first_id[pa] + cd.i, first_id[pb] + cd.j, cd.score});
            if (limbs[k].size() >= std::min(na, nb)) break;
        }
    }
    // Assembly: each person is a candidate id per part (-1 when absent) and a running score.
    struct Person { std::vector<int> part; double score = 0; int count = 0; };
    std::vector<Person> people;
    auto owner_of = [&](int part, int peak) {
        for (std::size_t i = 0; i < people.size(); ++i)
            if (people[i].part[part] == peak) return static_cast<int>(i);
        return -1;
    };
    for (std::size_t k = 0; k < layout.limbs.size(); ++k) {
        const int pa = layout.limbs[k][0], pb = layout.limbs[k][1];
        for (const auto& cn : limbs[k]) {
            const int ia = owner_of(pa, cn.a), ib = owner_of(pb, cn.b);
            if (ia >= 0 && ib >= 0) {
                if (ia == ib) continue;
                Person& x = people[ia];
                Person& y = people[ib];
                bool disjoint = true;
                for (int p = 0; p < layout.num_parts; ++p)
                    if (x.part[p] >= 0 && y.part[p] >= 0) disjoint = false;
                // Conflicting people keep the stronger claims made before this limb.
                if (!disjoint) continue;
                for (int p = 0; p < layout.num_parts; ++p)
                    if (y.part[p] >= 0) x.part[p] = y.part[p];
                x.score += y.score + cn.score;
                x.count += y.count;
                people.erase(people.begin() + ib);
            } else if (ia >= 0 || ib >= 0) {
                Person& x = people[ia >= 0 ? ia : ib];
                const int part = ia >= 0 ? pb : pa;
                const int peak = ia >= 0 ? cn.b : cn.a;
                if (x.part[part] < 0) {
                    x.part[part] = peak;
                    x.score += peak_score[peak] + cn.score;
                    ++x.count;
                }
            } else {
                Person x;
                x.part.assign(layout.num_parts, -1);
                x.part[pa] = cn.a;
                x.part[pb] = cn.b;
                x.score = peak_score[cn.a] + peak_score[cn.b] + cn.score;
                x.count = 2;
                people.push_back(std::move(x));
            }
        }
    }
    std::vector<Skeleton2D> out;
    for (const auto& person : people) {
        if (person.count < c.min_parts || person.score / person.count < c.min_mean_score) continue;
        Skeleton2D s;
        float sum = 0;
        for (int j = 0; j < kNumCocoJoints; ++j) {
            const int id = person.part[layout.coco_part[j]];
            if (id < 0) continue;
            const int p = layout.coco_part[j];
            const PartCandidate& pc = cand.parts[p][static_cast<std::size_t>(id - first_id[p])];
            s.joints[j].pixel = pc.pixel;
            s.joints[j].score = pc.score;
            s.joints[j].valid = true;
            sum += pc.score;
        }
        s.DeriveChest();
        s.score = sum / kNumCocoJoints;
        out.push_back(s);
    }
    std::sort(out.begin(), out.end(), [](const Skeleton2D& a, const Skeleton2D& b) { return a.score > b.score; });
    return out;
}

struct OpenPoseEstimator::Impl {
    cv::dnn::Net net;
};

OpenPoseEstimator::OpenPoseEstimator(OpenPoseConfig config) : config_(std::move(config)), impl_(std::make_unique<Impl>()) {
    namespace fs = std::filesystem;
    if (config_.model.empty() || !fs::exists(config_.model))
        PERCEPT_THROW("OpenPose model '{}' not found: give an OpenPose .caffemodel (with --prototxt) or .onnx",
                      config_.model);
    if (fs::path(config_.model).extension() == ".caffemodel" &&
        (config_.prototxt.empty() || !fs::exists(config_.prototxt)))
        PERCEPT_THROW("OpenPose Caffe model {} needs its prototxt (not found: '{}')", config_.model,
                      config_.prototxt);
    try {
        impl_->net = cv::dnn::readNet(config_.model, config_.prototxt);
    } catch (const cv::Exception& e) {
        PERCEPT_THROW("OpenCV cannot read OpenPose model {}: {}", config_.model, e.what());
    }
    if (impl_->net.empty()) PERCEPT_THROW("OpenCV read an empty network from {}", config_.model);
}

OpenPoseEstimator::~OpenPoseEstimator() = default;

nn::Tensor OpenPoseInput(const ColorImage& rgb, int input_height) {
    PERCEPT_ENSURE(!rgb.empty() && rgb.channels() == 3, "OpenPose needs a non-empty RGB image");
    PERCEPT_ENSURE(input_height >= 8, "OpenPose input height must be at least 8, not {}", input_height);
    const cv::Mat src(rgb.height(), rgb.width(), CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
    const int h = input_height;
    const int w = std::max(8, static_cast<int>(std::lround(double(rgb.width()) * h / rgb.height() / 8.0)) * 8);
    // OpenPose's Caffe models take BGR as x / 256 - 0.5 (its normalizeImage, mode 1);
    // blobFromImage computes (x - mean) * scale = (x - 128) / 256, swapping RGB to BGR.
    const cv::Mat blob = cv::dnn::blobFromImage(src, 1.0 / 256, cv::Size(w, h), cv::Scalar(128, 128, 128), true, false);
    nn::Tensor t({1, 3, h, w});
    std::copy(blob.ptr<float>(), blob.ptr<float>() + t.size(), t.data.begin());
    return t;
}

std::vector<Skeleton2D> OpenPoseEstimator::Estimate(const ColorImage& rgb) {
    nn::Tensor input = OpenPoseInput(rgb, config_.input_height);
    const int dims[4] = {1, 3, input.shape[2], input.shape[3]};
    impl_->net.setInput(cv::Mat(4, dims, CV_32F, input.data.data()));
    cv::Mat out = impl_->net.forward();
    PERCEPT_ENSURE(out.dims == 4 && out.size[0] == 1, "OpenPose output must be 1xCxHxW");
    const OpenPoseLayout& layout = LayoutForChannels(out.size[1]);
    const int mh = out.size[2], mw = out.size[3];
    const float* base = out.ptr<float>();
    const float* pafs = base + static_cast<std::size_t>(layout.HeatmapChannels()) * mw * mh;
    return DecodeOpenPose(base, pafs, mw, mh, layout, config_, double(rgb.width()) / mw, double(rgb.height()) / mh);
}

}  // namespace percept::pose
