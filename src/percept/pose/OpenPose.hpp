#pragma once
/// OpenPose (Cao et al., "Realtime Multi-Person 2D Pose Estimation using Part Affinity Fields",
/// CVPR 2017): any OpenPose-format Caffe or ONNX model through OpenCV DNN, and the bottom-up
/// decoder: part peaks from the confidence maps, limb candidates scored by the line integral of
/// the part affinity field, greedy bipartite matching per limb, and assembly into people.

#include "percept/nn/Tensor.hpp"
#include "percept/pose/PoseEstimator2D.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace percept::pose {

/// The channel layout of one OpenPose body model.
struct OpenPoseLayout {
    std::string name;                          ///< "COCO_18", "BODY_25"
    int num_parts = 0;                         ///< heatmap channels without the background
    std::vector<std::array<int, 2>> limbs;     ///< (part a, part b), network order
    std::vector<std::array<int, 2>> paf;       ///< (x channel, y channel) of each limb, from PAF start
    std::array<int, 17> coco_part{};           ///< the model's part for each COCO-17 joint
    int HeatmapChannels() const { return num_parts + 1; }
    int PafChannels() const { return 2 * static_cast<int>(limbs.size()); }
};
const OpenPoseLayout& Coco18Layout();
const OpenPoseLayout& Body25Layout();
/// The layout whose heatmap + PAF channel count is `channels` (57: COCO_18, 78: BODY_25);
/// throws percept::Error otherwise.
const OpenPoseLayout& LayoutForChannels(int channels);

struct OpenPoseConfig {
    std::string model;              ///< .caffemodel (with prototxt) or .onnx
    std::string prototxt;           ///< the Caffe network description, for .caffemodel
    int input_height = 368;         ///< the network input height; the width keeps the aspect
    int upsample = 4;               ///< maps are upsampled by this factor before peak finding
    float peak_threshold = 0.1f;    ///< confidence map peaks below are ignored (OpenPose: 0.05-0.1)
    int paf_samples = 10;           ///< points along a limb for the PAF line integral
    float paf_threshold = 0.05f;    ///< a sample counts when its PAF · limb direction exceeds this
    float min_sample_fraction = 0.8f;  ///< of samples above paf_threshold, for a limb candidate
    int min_parts = 4;              ///< people with fewer parts are dropped
    float min_mean_score = 0.4f;    ///< ... or with a lower mean part + limb score
};

/// Decodes people from planar maps at one resolution (W x H each): `heatmaps` holds
/// layout.HeatmapChannels() maps, `pafs` layout.PafChannels(). Coordinates are in map pixels
/// times (scale_x, scale_y), i.e. image pixels when the scales are image / map size.
std::vector<Skeleton2D> DecodeOpenPose(const float* heatmaps, const float* pafs, int width, int height,
                                       const OpenPoseLayout& layout, const OpenPoseConfig& config,
                                       double scale_x = 1.0, double scale_y = 1.0);

/// The network input for an RGB image: 1x3xHxW (NCHW), BGR, resized to `input_height` with the
/// width keeping the aspect (a multiple of 8), each value x / 256 - 0.5 as OpenPose feeds its
/// Caffe models.
nn::Tensor OpenPoseInput(const ColorImage& rgb, int input_height);

/// A joint candidate of a bottom-up detector: image pixels and the part confidence.
struct PartCandidate {
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
    float score = 0.0f;
};
/// The input of the decoder's grouping stage: the candidates of every part of a layout and, for
/// each limb of the layout (in layout order), the affinity score of every candidate pair as a
/// |parts[a]| x |parts[b]| row-major matrix (<= 0: no limb; empty: no candidate pairs).
struct PartCandidates {
    std::vector<std::vector<PartCandidate>> parts;
    std::vector<std::vector<float>> limb_scores;
};

/// The grouping stage alone (what DecodeOpenPose runs after peak finding and PAF scoring):
/// greedy bipartite matching per limb, strongest pairs first, then assembly of limbs into people
/// and the min_parts / min_mean_score filter. Used on detections that come without heatmaps
/// (e.g. the Shelf benchmark's published candidates and PAF scores). Throws percept::Error when
/// the sizes do not fit the layout.
std::vector<Skeleton2D> AssembleOpenPose(const PartCandidates& candidates, const OpenPoseLayout& layout,
                                         const OpenPoseConfig& config);

class OpenPoseEstimator final : public PoseEstimator2D {
public:
    /// Loads the model through OpenCV DNN. Throws percept::Error naming the file when it is
    /// missing or OpenCV cannot read it.
    explicit OpenPoseEstimator(OpenPoseConfig config);
    ~OpenPoseEstimator() override;
    std::vector<Skeleton2D> Estimate(const ColorImage& rgb) override;
    std::string Name() const override { return "openpose"; }

private:
    struct Impl;
    OpenPoseConfig config_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::pose
