#include "percept/fusion/BodyPartForest.hpp"

#include "percept/core/Error.hpp"
#include "percept/core/Files.hpp"
#include "percept/core/Random.hpp"
#include "percept/fusion/BodyParts.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <numeric>
#include <thread>

namespace percept::fusion {
namespace {

constexpr char kMagic[8] = {'P', 'R', 'C', 'P', 'T', 'B', 'P', 'F'};
constexpr std::uint32_t kVersion = 1;
constexpr int kBins = 32;  // thresholds tried per candidate feature

// The depth a feature reads: the far value outside the image, on invalid pixels and beyond far.
inline float Probe(const DepthImageF& d, int x, int y, float far) {
    if (x < 0 || y < 0 || x >= d.width() || y >= d.height()) return far;
    const float v = d(x, y);
    return (v > 0.0f && v < far) ? v : far;
}

// Rounds half away from zero, as std::lround, without the library call (the forest's hot path).
inline int Round(float v) { return static_cast<int>(v + (v >= 0.0f ? 0.5f : -0.5f)); }

// Shotton Eq. 1 at pixel (x, y) of depth d0 there.
inline float Response(const DepthImageF& d, int x, int y, float d0, float fx, float fy, float ux, float uy,
                      float vx, float vy, float far) {
    const float sx = fx / d0, sy = fy / d0;
    const float a = Probe(d, x + Round(ux * sx), y + Round(uy * sy), far);
    if (vx == 0.0f && vy == 0.0f) return a - d0;
    const float b = Probe(d, x + Round(vx * sx), y + Round(vy * sy), far);
    return a - b;
}

struct Sample {
    std::uint32_t image;
    std::uint16_t x, y;
    float depth;
    std::uint8_t label;
};

inline double XLogX(double x) { return x > 0 ? x * std::log(x) : 0.0; }

// Sum over labels of w log w, and the total W: the weighted entropy of a set is log W − S / W,
// so W·H = W log W − S.
double WeightedEntropyTimesWeight(const double* counts, int n) {
    double w = 0, s = 0;
    for (int c = 0; c < n; ++c) {
        w += counts[c];
        s += XLogX(counts[c]);
    }
    return XLogX(w) - s;
}

class TreeBuilder {
public:
    TreeBuilder(std::span<const DepthCrop> images, std::span<const Sample> samples, std::span<const double> weights,
                const ForestTrainingConfig& config, std::uint64_t seed)
        : images_(images), samples_(samples), weights_(weights), c_(config), rng_(seed) {}

    BodyPartForest::Tree Build(std::vector<std::uint32_t> indices) {
        Grow(indices, 0, indices.size(), 0);
        return std::move(tree_);
    }
    int depth() const { return max_depth_seen_; }

private:
    float ResponseOf(const Sample& s, const BodyPartForest::Node& f) const {
        const DepthCrop& im = images_[s.image];
        return Response(im.depth, s.x, s.y, s.depth, im.fx, im.fy, f.ux, f.uy, f.vx, f.vy, c_.far_m);
    }

    int MakeLeaf(std::span<const std::uint32_t> idx) {
        std::array<double, kNumLabels> h{};
        for (auto i : idx) h[samples_[i].label] += weights_[samples_[i].label];
        const double total = std::accumulate(h.begin(), h.end(), 0.0);
        const std::size_t leaf = tree_.leaves.size() / kNumLabels;
        for (int c = 0; c < kNumLabels; ++c)
            tree_.leaves.push_back(static_cast<std::uint8_t>(std::lround(total > 0 ? 255.0 * h[c] / total : 0.0)));
        return static_cast<int>(leaf);
    }

    BodyPartForest::Node RandomFeature() {
        const double r = c_.max_offset_m;
        BodyPartForest::Node f;
        f.ux = static_cast<float>(rng_.Uniform(-r, r));
        f.uy = static_cast<float>(rng_.Uniform(-r, r));
        if (rng_.Chance(0.5)) {
            f.vx = static_cast<float>(rng_.Uniform(-r, r));
            f.vy = static_cast<float>(rng_.Uniform(-r, r));
        }
        return f;
    }

    // Grows the node holding indices[begin, end); returns its index in tree_.nodes.
    int Grow(std::vector<std::uint32_t>& indices, std::size_t begin, std::size_t end, int depth) {
        const int node = static_cast<int>(tree_.nodes.size());
        tree_.nodes.emplace_back();
        max_depth_seen_ = std::max(max_depth_seen_, depth);
        const std::span<const std::uint32_t> all(indices.data() + begin, end - begin);
        const std::size_t n = all.size();
        bool pure = true;
        for (auto i : all) pure = pure && samples_[i].label == samples_[all[0]].label;
        if (depth >= c_.max_depth || n < 2 * static_cast<std::size_t>(c_.min_leaf) || pure) {
            tree_.nodes[node].left = -1;
            tree_.nodes[node].right = MakeLeaf(all);
            return node;
        }
        // The pixels the split is chosen on: all, or a random subset.
        sub_.assign(all.begin(), all.end());
        const std::size_t m = std::min<std::size_t>(n, static_cast<std::size_t>(c_.node_samples));
        for (std::size_t k = 0; k < m; ++k) std::swap(sub_[k], sub_[k + rng_.Next() % (n - k)]);
        sub_.resize(m);

        double best_cost = std::numeric_limits<double>::infinity();
        BodyPartForest::Node best;
        std::array<double, kNumLabels> parent{};
        for (auto i : sub_) parent[samples_[i].label] += weights_[samples_[i].label];
        const double parent_cost = WeightedEntropyTimesWeight(parent.data(), kNumLabels);
        std::vector<float> values(m);
        std::array<float, kBins> thresholds{};
        std::vector<double> hist(static_cast<std::size_t>(kBins + 1) * kNumLabels);
        for (int k = 0; k < c_.candidates; ++k) {
            BodyPartForest::Node f = RandomFeature();
            for (std::size_t j = 0; j < m; ++j) values[j] = ResponseOf(samples_[sub_[j]], f);
            for (auto& t : thresholds) t = values[rng_.Next() % m];
            std::sort(thresholds.begin(), thresholds.end());
            const int nt = static_cast<int>(std::unique(thresholds.begin(), thresholds.end()) - thresholds.begin());
            std::fill(hist.begin(), hist.end(), 0.0);
            // Bin b holds responses in [t_{b-1}, t_b): a split at threshold t_b sends bins 0..b left.
            for (std::size_t j = 0; j < m; ++j) {
                const int b = static_cast<int>(std::upper_bound(thresholds.begin(), thresholds.begin() + nt, values[j]) -
                                               thresholds.begin());
                const std::uint8_t l = samples_[sub_[j]].label;
                hist[static_cast<std::size_t>(b) * kNumLabels + l] += weights_[l];
            }
            std::array<double, kNumLabels> left{}, right = parent;
            for (int b = 0; b < nt; ++b) {  // threshold t_b: bins 0..b go left (values < t_b)
                for (int c = 0; c < kNumLabels; ++c) {
                    const double h = hist[static_cast<std::size_t>(b) * kNumLabels + c];
                    left[c] += h;
                    right[c] -= h;
                }
                const double cost = WeightedEntropyTimesWeight(left.data(), kNumLabels) +
                                    WeightedEntropyTimesWeight(right.data(), kNumLabels);
                if (cost < best_cost) {
                    best_cost = cost;
                    best = f;
                    best.threshold = thresholds[b];
                }
            }
        }
        if (!(best_cost < parent_cost - 1e-9)) {
            tree_.nodes[node].left = -1;
            tree_.nodes[node].right = MakeLeaf(all);
            return node;
        }
        // Partition all of the node's pixels by the chosen split.
        auto mid = std::partition(indices.begin() + static_cast<std::ptrdiff_t>(begin),
                                  indices.begin() + static_cast<std::ptrdiff_t>(end),
                                  [&](std::uint32_t i) { return ResponseOf(samples_[i], best) < best.threshold; });
        const std::size_t split = static_cast<std::size_t>(mid - indices.begin());
        if (split == begin || split == end) {
            tree_.nodes[node].left = -1;
            tree_.nodes[node].right = MakeLeaf(all);
            return node;
        }
        const int l = Grow(indices, begin, split, depth + 1);
        const int r = Grow(indices, split, end, depth + 1);
        best.left = l;
        best.right = r;
        tree_.nodes[node] = best;
        return node;
    }

    std::span<const DepthCrop> images_;
    std::span<const Sample> samples_;
    std::span<const double> weights_;
    const ForestTrainingConfig& c_;
    Rng rng_;
    BodyPartForest::Tree tree_;
    std::vector<std::uint32_t> sub_;
    int max_depth_seen_ = 0;
};

// FNV-1a, 64 bits.
struct Fnv {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    void Add(const void* p, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
    }
};

class Writer {
public:
    explicit Writer(std::ofstream& out) : out_(out) {}
    void Bytes(const void* p, std::size_t n) {
        out_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
        fnv_.Add(p, n);
    }
    template <typename T>
    void Value(T v) { Bytes(&v, sizeof v); }
    std::uint64_t hash() const { return fnv_.h; }

private:
    std::ofstream& out_;
    Fnv fnv_;
};

class Reader {
public:
    Reader(const std::string& data, const std::filesystem::path& file) : data_(data), file_(file) {}
    void Bytes(void* p, std::size_t n, const char* what) {
        if (data_.size() - pos_ < n)
            PERCEPT_THROW("{}: truncated body-part forest: it ends after {} bytes, in the {} (download or train it again)",
                          file_.string(), data_.size(), what);
        std::memcpy(p, data_.data() + pos_, n);
        pos_ += n;
    }
    template <typename T>
    T Value(const char* what) {
        T v;
        Bytes(&v, sizeof v, what);
        return v;
    }
    std::size_t pos() const { return pos_; }
    std::size_t left() const { return data_.size() - pos_; }

private:
    const std::string& data_;
    const std::filesystem::path& file_;
    std::size_t pos_ = 0;
};

}  // namespace

BodyPartForest BodyPartForest::Train(std::span<const DepthCrop> images, const ForestTrainingConfig& config,
                                     ForestTrainingStats* stats, const std::function<void(const std::string&)>& progress) {
    const auto& c = config;
    PERCEPT_ENSURE(c.trees >= 1 && c.trees <= 64, "trees must be in [1, 64], not {}", c.trees);
    PERCEPT_ENSURE(c.max_depth >= 1 && c.max_depth <= 30, "max_depth must be in [1, 30], not {}", c.max_depth);
    PERCEPT_ENSURE(c.candidates >= 1 && c.node_samples >= 2 && c.min_leaf >= 1 && c.pixels_per_image >= 1,
                   "candidates, node_samples, min_leaf and pixels_per_image must be positive");
    PERCEPT_ENSURE(c.max_offset_m > 0 && c.max_offset_m < 5, "max_offset_m must be in (0, 5) m, not {}", c.max_offset_m);
    PERCEPT_ENSURE(c.far_m > 1 && c.far_m < 100, "far_m must be in (1, 100) m, not {}", c.far_m);
    const auto t0 = std::chrono::steady_clock::now();
    // Sample foreground pixels of every image.
    std::vector<Sample> samples;
    Rng rng(c.seed);
    std::vector<std::pair<int, int>> fg;
    for (std::size_t i = 0; i < images.size(); ++i) {
        const DepthCrop& im = images[i];
        PERCEPT_ENSURE(im.depth.width() == im.labels.width() && im.depth.height() == im.labels.height(),
                       "training image {}: depth {}x{} and labels {}x{} differ", i, im.depth.width(), im.depth.height(),
                       im.labels.width(), im.labels.height());
        PERCEPT_ENSURE(im.fx > 0 && im.fy > 0, "training image {}: focal lengths must be positive", i);
        PERCEPT_ENSURE(im.depth.width() < 65536 && im.depth.height() < 65536, "training image {} is too large", i);
        fg.clear();
        for (int y = 0; y < im.depth.height(); ++y)
            for (int x = 0; x < im.depth.width(); ++x) {
                const float d = im.depth(x, y);
                if (d > 0 && d < c.far_m && im.labels(x, y) > 0 && im.labels(x, y) < kNumLabels) fg.emplace_back(x, y);
            }
        const std::size_t take = std::min<std::size_t>(fg.size(), static_cast<std::size_t>(c.pixels_per_image));
        for (std::size_t k = 0; k < take; ++k) {
            std::swap(fg[k], fg[k + rng.Next() % (fg.size() - k)]);
            const auto [x, y] = fg[k];
            samples.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                               im.depth(x, y), im.labels(x, y)});
        }
    }
    PERCEPT_ENSURE(!samples.empty(), "no labelled foreground pixel in the {} training images", images.size());
    std::array<double, kNumLabels> freq{};
    for (const auto& s : samples) freq[s.label] += 1;
    std::vector<double> weights(kNumLabels, 1.0);
    if (c.balance_labels)
        for (int l = 0; l < kNumLabels; ++l)
            weights[static_cast<std::size_t>(l)] = freq[static_cast<std::size_t>(l)] > 0 ? samples.size() / (kNumLabels * freq[l]) : 0.0;

    BodyPartForest forest;
    forest.far_m_ = c.far_m;
    forest.trees_.resize(static_cast<std::size_t>(c.trees));
    std::vector<int> depths(static_cast<std::size_t>(c.trees), 0);
    std::atomic<int> next{0};
    std::mutex log_mutex;
    const auto work = [&] {
        for (int t; (t = next++) < c.trees;) {
            Rng tree_rng(SubSeed(c.seed, 0x7ee, static_cast<std::uint64_t>(t)));
            std::vector<std::uint32_t> bag(samples.size());  // bootstrap
            for (auto& b : bag) b = static_cast<std::uint32_t>(tree_rng.Next() % samples.size());
            TreeBuilder builder(images, samples, weights, c, tree_rng.Next());
            forest.trees_[static_cast<std::size_t>(t)] = builder.Build(std::move(bag));
            depths[static_cast<std::size_t>(t)] = builder.depth();
            if (progress) {
                std::lock_guard lock(log_mutex);
                progress(fmt::format("tree {} of {}: {} nodes, depth {}", t + 1, c.trees,
                                     forest.trees_[static_cast<std::size_t>(t)].nodes.size(), builder.depth()));
            }
        }
    };
    const int threads = std::max(1, std::min(c.trees, c.threads > 0 ? c.threads
                                                                      : static_cast<int>(std::thread::hardware_concurrency())));
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
    if (stats) {
        stats->images = images.size();
        stats->pixels = samples.size();
        stats->nodes = forest.NodeCount();
        stats->leaves = 0;
        for (const auto& t : forest.trees_) stats->leaves += t.leaves.size() / kNumLabels;
        stats->depth = *std::max_element(depths.begin(), depths.end());
        stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return forest;
}

std::size_t BodyPartForest::NodeCount() const {
    std::size_t n = 0;
    for (const auto& t : trees_) n += t.nodes.size();
    return n;
}

std::size_t BodyPartForest::MemoryBytes() const {
    std::size_t n = sizeof(*this);
    for (const auto& t : trees_) n += sizeof(Tree) + t.nodes.capacity() * sizeof(Node) + t.leaves.capacity();
    return n;
}

void BodyPartForest::Save(const std::filesystem::path& file) const {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    if (!out) PERCEPT_THROW("{}: cannot write the body-part forest", file.string());
    Writer w(out);
    w.Bytes(kMagic, sizeof kMagic);
    w.Value<std::uint32_t>(kVersion);
    w.Value<std::uint32_t>(kNumLabels);
    w.Value<std::uint32_t>(static_cast<std::uint32_t>(trees_.size()));
    w.Value<float>(far_m_);
    for (const auto& t : trees_) {
        w.Value<std::uint32_t>(static_cast<std::uint32_t>(t.nodes.size()));
        for (const auto& n : t.nodes) {
            w.Value(n.ux), w.Value(n.uy), w.Value(n.vx), w.Value(n.vy), w.Value(n.threshold);
            w.Value(n.left), w.Value(n.right);
        }
        w.Value<std::uint32_t>(static_cast<std::uint32_t>(t.leaves.size() / kNumLabels));
        w.Bytes(t.leaves.data(), t.leaves.size());
    }
    w.Value<std::uint32_t>(kNumJoints);
    for (const auto& o : offsets_) w.Value(static_cast<float>(o[0])), w.Value(static_cast<float>(o[1]));
    const std::uint64_t h = w.hash();
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    out.close();
    if (!out) PERCEPT_THROW("{}: writing the body-part forest failed (disk full?)", file.string());
}

BodyPartForest BodyPartForest::Load(const std::filesystem::path& file) {
    RequireRegularFile(file, "body-part forest file");
    std::ifstream in(file, std::ios::binary);
    if (!in) PERCEPT_THROW("{}: cannot open the body-part forest", file.string());
    const auto size = std::filesystem::file_size(file);
    if (size > (std::uintmax_t{1} << 31)) PERCEPT_THROW("{}: {} bytes is too large for a body-part forest", file.string(), size);
    std::string data(static_cast<std::size_t>(size), '\0');
    in.read(data.data(), static_cast<std::streamsize>(size));
    if (!in) PERCEPT_THROW("{}: reading the body-part forest failed", file.string());
    Reader r(data, file);
    char magic[8];
    if (data.size() < sizeof magic || std::memcmp(data.data(), kMagic, sizeof magic) != 0)
        PERCEPT_THROW("{}: not a percept body-part forest (no PRCPTBPF header; make one with `percept train body-parts`)",
                      file.string());
    r.Bytes(magic, sizeof magic, "header");
    const auto version = r.Value<std::uint32_t>("header");
    if (version != kVersion)
        PERCEPT_THROW("{}: body-part forest version {}, this percept reads version {} (train it again with this percept)",
                      file.string(), version, kVersion);
    const auto labels = r.Value<std::uint32_t>("header");
    if (labels != kNumLabels)
        PERCEPT_THROW("{}: the forest has {} labels, percept's body model has {}", file.string(), labels, kNumLabels);
    const auto trees = r.Value<std::uint32_t>("header");
    if (trees < 1 || trees > 64) PERCEPT_THROW("{}: {} trees (1 to 64 expected)", file.string(), trees);
    BodyPartForest f;
    f.far_m_ = r.Value<float>("header");
    if (!(f.far_m_ > 1 && f.far_m_ < 100)) PERCEPT_THROW("{}: far value {} m is out of (1, 100)", file.string(), f.far_m_);
    f.trees_.resize(trees);
    for (std::uint32_t t = 0; t < trees; ++t) {
        Tree& tree = f.trees_[t];
        const auto nodes = r.Value<std::uint32_t>("node count");
        if (nodes < 1 || std::size_t{nodes} * 28 > r.left())
            PERCEPT_THROW("{}: tree {} claims {} nodes, more than the file holds (truncated?)", file.string(), t, nodes);
        tree.nodes.resize(nodes);
        for (auto& n : tree.nodes) {
            n.ux = r.Value<float>("nodes"), n.uy = r.Value<float>("nodes"), n.vx = r.Value<float>("nodes");
            n.vy = r.Value<float>("nodes"), n.threshold = r.Value<float>("nodes");
            n.left = r.Value<std::int32_t>("nodes"), n.right = r.Value<std::int32_t>("nodes");
        }
        const auto leaves = r.Value<std::uint32_t>("leaf count");
        if (std::size_t{leaves} * kNumLabels > r.left())
            PERCEPT_THROW("{}: tree {} claims {} leaves, more than the file holds (truncated?)", file.string(), t, leaves);
        tree.leaves.resize(std::size_t{leaves} * kNumLabels);
        r.Bytes(tree.leaves.data(), tree.leaves.size(), "leaves");
        // Every child index must point forward inside the tree (no cycles), every leaf exist.
        for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
            const Node& n = tree.nodes[i];
            const bool finite = std::isfinite(n.ux) && std::isfinite(n.uy) && std::isfinite(n.vx) && std::isfinite(n.vy) &&
                                std::isfinite(n.threshold);
            const bool ok = n.left < 0 ? (n.right >= 0 && static_cast<std::uint32_t>(n.right) < leaves)
                                       : (finite && static_cast<std::size_t>(n.left) > i &&
                                          static_cast<std::size_t>(n.right) > i && static_cast<std::uint32_t>(n.left) < nodes &&
                                          static_cast<std::uint32_t>(n.right) < nodes);
            if (!ok) PERCEPT_THROW("{}: tree {} node {} is inconsistent (corrupt file)", file.string(), t, i);
        }
    }
    const auto joints = r.Value<std::uint32_t>("joint offsets");
    if (joints != kNumJoints) PERCEPT_THROW("{}: {} joint offsets, percept's joint model has {}", file.string(), joints, kNumJoints);
    for (auto& o : f.offsets_) {
        o[0] = r.Value<float>("joint offsets"), o[1] = r.Value<float>("joint offsets");
        if (!std::isfinite(o[0]) || !std::isfinite(o[1]) || std::abs(o[0]) > 0.5 || std::abs(o[1]) > 0.5)
            PERCEPT_THROW("{}: a joint offset is not finite or beyond 0.5 m (corrupt file)", file.string());
    }
    const std::size_t body = r.pos();
    const auto stored = r.Value<std::uint64_t>("checksum");
    if (r.left() != 0) PERCEPT_THROW("{}: {} bytes after the forest's checksum (not one forest file)", file.string(), r.left());
    Fnv fnv;
    fnv.Add(data.data(), body);
    if (fnv.h != stored)
        PERCEPT_THROW("{}: checksum mismatch: the body-part forest is corrupt (download or train it again)", file.string());
    return f;
}

void BodyPartForest::Distribution(const DepthImageF& depth, float fx, float fy, int x, int y, std::span<int> sums) const {
    std::fill(sums.begin(), sums.end(), 0);
    const float d0 = depth(x, y);
    if (!(d0 > 0 && d0 < far_m_)) return;
    for (const auto& t : trees_) {
        const Node* nodes = t.nodes.data();
        const Node* n = nodes;
        while (n->left >= 0)
            n = nodes + (Response(depth, x, y, d0, fx, fy, n->ux, n->uy, n->vx, n->vy, far_m_) < n->threshold ? n->left : n->right);
        const std::uint8_t* p = t.leaves.data() + static_cast<std::size_t>(n->right) * kNumLabels;
        for (int c = 0; c < kNumLabels && c < static_cast<int>(sums.size()); ++c) sums[c] += p[c];
    }
}

void BodyPartForest::Classify(const DepthImageF& depth, float fx, float fy, LabelImage& labels, Image<float>* confidence,
                              int stride, const std::array<int, 4>* window) const {
    PERCEPT_ENSURE(!trees_.empty(), "the body-part forest is empty");
    PERCEPT_ENSURE(stride >= 1 && stride <= 16, "stride must be in [1, 16], not {}", stride);
    labels.Resize(depth.width(), depth.height());
    labels.Fill(0);
    if (confidence) {
        confidence->Resize(depth.width(), depth.height());
        confidence->Fill(0.0f);
    }
    std::array<int, kNumLabels> sums{};
    const float norm = 1.0f / (255.0f * static_cast<float>(trees_.size()));
    const int wx0 = window ? std::max(0, (*window)[0]) : 0, wy0 = window ? std::max(0, (*window)[1]) : 0;
    const int wx1 = window ? std::min(depth.width() - 1, (*window)[2]) : depth.width() - 1;
    const int wy1 = window ? std::min(depth.height() - 1, (*window)[3]) : depth.height() - 1;
    for (int y = wy0; y <= wy1; y += stride)
        for (int x = wx0; x <= wx1; x += stride) {
            const float d0 = depth(x, y);
            if (!(d0 > 0 && d0 < far_m_)) continue;
            Distribution(depth, fx, fy, x, y, sums);
            const int best = static_cast<int>(std::max_element(sums.begin() + 1, sums.end()) - sums.begin());
            for (int yy = y; yy < std::min(y + stride, wy1 + 1); ++yy)
                for (int xx = x; xx < std::min(x + stride, wx1 + 1); ++xx) {
                    const float d = depth(xx, yy);
                    if (!(d > 0 && d < far_m_)) continue;
                    labels(xx, yy) = static_cast<std::uint8_t>(best);
                    if (confidence) (*confidence)(xx, yy) = sums[static_cast<std::size_t>(best)] * norm;
                }
        }
}

}  // namespace percept::fusion
