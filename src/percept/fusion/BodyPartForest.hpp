#pragma once
/// A randomized decision forest that labels the pixels of a depth image with body parts
/// (Shotton et al., "Real-time human pose recognition in parts from single depth images", CVPR
/// 2011; the classifier of seed thesis Sec. 3.4.2, after Buys et al.).
///
/// Feature (Shotton Eq. 1): f(x) = d(x + u / d(x)) − d(x + v / d(x)), with u, v offsets in
/// metres at the person (pixels = offset · focal / depth, so the response does not change with
/// distance) and d() = the far value outside the image or on the background. A split sends a
/// pixel left when f(x) < threshold. Leaves hold the distribution over kNumLabels labels.
///
/// Training (Shotton Sec. 3.4): per tree a bootstrap of the sampled pixels; at each node
/// `candidates` random (u, v) pairs (half of them unary, v = 0), for each the best threshold by
/// information gain over every gap of the sorted responses of at most `node_samples` of the
/// node's pixels; depth-first up to `max_depth`, leaves below `min_leaf` pixels.
///
/// File format (binary, little-endian): "PRCPTBPF", uint32 version (1), uint32 labels, uint32
/// trees, float far_m, then per tree uint32 nodes, nodes of 7 × 4 bytes (ux, uy, vx, vy,
/// threshold as float; left, right as int32: left < 0 marks a leaf and right is its index),
/// uint32 leaves, leaves × labels bytes (probability × 255); then uint32 joints (kNumJoints) and
/// joints × 2 floats, the joint offsets (JointEstimatorConfig::offsets); then uint64 FNV-1a of
/// all that precedes it.

#include "percept/core/Image.hpp"
#include "percept/core/JointModel.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace percept::fusion {

/// One depth image of a training set, cropped: pixel (x, y) of the crop is (x0 + x, y0 + y) of
/// the original image, whose focal lengths are fx, fy. Depth in metres; the far value (or any
/// depth at or beyond it) is background.
struct DepthCrop {
    DepthImageF depth;
    LabelImage labels;  ///< kNumLabels labels, 0 = background
    int x0 = 0, y0 = 0;
    float fx = 0, fy = 0;
};

struct ForestTrainingConfig {
    int trees = 3;             ///< Shotton: 3
    int max_depth = 20;        ///< Shotton: 20
    int candidates = 400;      ///< (u, v) pairs tried per node
    int node_samples = 4000;   ///< pixels a node's split is chosen on (at most)
    int min_leaf = 20;         ///< fewer pixels: the node becomes a leaf
    int pixels_per_image = 800;  ///< foreground pixels sampled per image (Shotton: 2000)
    double max_offset_m = 0.5;   ///< |u|, |v| components at most this (metres at the person)
    float far_m = 10.0f;         ///< background depth (seed Eq. 3.10)
    /// Leaf distributions weighted by the inverse label frequency of the training pixels (small
    /// parts such as hands are then not swamped by the torso).
    bool balance_labels = true;
    std::uint64_t seed = 1;
    int threads = 0;  ///< trees trained in parallel (0: one per core)
};

struct ForestTrainingStats {
    std::size_t images = 0, pixels = 0, nodes = 0, leaves = 0;
    int depth = 0;
    double seconds = 0;
};

class BodyPartForest {
public:
    struct Node {
        float ux = 0, uy = 0, vx = 0, vy = 0, threshold = 0;
        std::int32_t left = -1, right = 0;  ///< left < 0: a leaf, right its index
    };
    struct Tree {
        std::vector<Node> nodes;
        std::vector<std::uint8_t> leaves;  ///< leaves × kNumLabels, probability × 255
    };

    BodyPartForest() = default;
    /// Trains on `images` (see ForestTrainingConfig). `progress` gets a line now and then.
    /// Throws percept::Error without any foreground pixel or for invalid settings.
    static BodyPartForest Train(std::span<const DepthCrop> images, const ForestTrainingConfig& config,
                                ForestTrainingStats* stats = nullptr,
                                const std::function<void(const std::string&)>& progress = {});

    /// Throws percept::Error naming the file: missing, not a regular file, not a percept forest,
    /// another version, truncated, checksum mismatch, or inconsistent contents.
    static BodyPartForest Load(const std::filesystem::path& file);
    /// Throws percept::Error when the file cannot be written.
    void Save(const std::filesystem::path& file) const;

    bool empty() const { return trees_.empty(); }
    int trees() const { return static_cast<int>(trees_.size()); }
    float far_m() const { return far_m_; }
    std::size_t NodeCount() const;
    std::size_t MemoryBytes() const;
    const std::vector<Tree>& tree_data() const { return trees_; }
    using JointOffsets = std::array<std::array<double, 2>, kNumJoints>;
    /// The joint offsets measured at training (zero unless set).
    const JointOffsets& joint_offsets() const { return offsets_; }
    void set_joint_offsets(const JointOffsets& offsets) { offsets_ = offsets; }

    /// Labels every foreground pixel (0 < depth < far, finite) of `depth` (metres; the image's
    /// focal lengths fx, fy). `labels` gets the most probable label (0 on the background);
    /// `confidence`, when given, that label's mean probability. With `stride` > 1 only every
    /// stride-th pixel of every stride-th row is classified and the rest copy their block's.
    /// `window` (x0, y0, x1, y1, inclusive), when given, limits the labelled pixels (the features
    /// still read the whole image); the rest are 0.
    void Classify(const DepthImageF& depth, float fx, float fy, LabelImage& labels,
                  Image<float>* confidence = nullptr, int stride = 1, const std::array<int, 4>* window = nullptr) const;
    /// The summed leaf distributions of the trees at one pixel (kNumLabels values; for tests and
    /// the naive baseline). Precondition: the pixel is inside the image.
    void Distribution(const DepthImageF& depth, float fx, float fy, int x, int y,
                      std::span<int> sums) const;

private:
    std::vector<Tree> trees_;
    float far_m_ = 10.0f;
    JointOffsets offsets_{};
};

}  // namespace percept::fusion
