#pragma once
/// PoseNet (MobileNetV1, multi-person, bottom-up) on OpenCV DNN, with the multi-person decoder
/// of Papandreou et al., "PersonLab" (ECCV 2018) as used by TF.js PoseNet: keypoint heatmaps,
/// short-range offsets, and mid-range forward/backward displacements along the kinematic tree.

#include "percept/nn/Tensor.hpp"
#include "percept/pose/PoseEstimator2D.hpp"

#include <memory>
#include <string>
#include <vector>

namespace percept::pose {

struct PoseNetConfig {
    std::string model = "human-models/posenet.json";  ///< TF.js graph, found via nn::FindModelFile
    /// Network input sizes (square, (size - 1) % 16 == 0); several sizes = multi-scale, the poses
    /// of all scales merged by keypoint NMS.
    std::vector<int> input_sizes = {385};
    float part_score_threshold = 0.5f;  ///< a heatmap cell this strong can seed a pose (TF.js default)
    int local_maximum_radius = 1;       ///< seeds are maxima within this many cells
    float nms_radius_px = 20.f;         ///< same-keypoint radius (input pixels) that suppresses a seed
    int refine_steps = 2;               ///< offset refinements of each displaced keypoint
    int max_poses = 10;
    /// Poses scoring below this are dropped. 0.25 finds every person of the six face-api sample
    /// photos, with one value for all.
    float pose_score_threshold = 0.25f;
    float keypoint_score_threshold = 0.3f;  ///< joints below are kept but marked invalid
    int threads = 0;                         ///< OpenCV threads, process-wide (nn::NetworkConfig); 0: unchanged
    /// Keep the aspect ratio: the image is scaled to fit the square input and padded (black,
    /// as TF.js PoseNet's padAndResizeTo). Off: squashed to the square (distorts 16:9 frames).
    bool letterbox = true;
    /// A pose is dropped when its pose-to-pose OKS with a stronger one (or with that one's
    /// left/right mirror) exceeds this: the same person drawn twice, whole, partly or
    /// mirrored. 0 turns the suppression off.
    float duplicate_oks = 0.5f;
};

/// The raw heads of one PoseNet forward pass, NHWC with batch 1 (H x W cells).
struct PoseNetOutputs {
    nn::Tensor heatmap;   ///< 17 logits per cell
    nn::Tensor offsets;   ///< 34: dy for keypoints 0..16, then dx
    nn::Tensor fwd;       ///< 32: dy for edges 0..15, then dx (parent -> child)
    nn::Tensor bwd;       ///< 32: child -> parent
    int output_stride = 16;
};

/// Decodes poses in network-input pixel coordinates (x right, y down). Heatmaps are logits
/// (sigmoid applied here). Pose score = mean over the 17 keypoints of their scores, counting
/// zero for a keypoint within nms_radius of the same keypoint of a stronger pose.
std::vector<Skeleton2D> DecodePoseNet(const PoseNetOutputs& out, const PoseNetConfig& config);

/// Object keypoint similarity of pose `b` against pose `a` (COCO's per-keypoint constants):
/// the mean over the keypoints valid in both of exp(−d² / (2 s² k²)), with s² the area of a's
/// keypoint box; the denominator counts b's valid keypoints, so a partial copy of a (few
/// keypoints, all on a's) scores as high as a whole one. 0 when they share none.
double PoseOks(const Skeleton2D& a, const Skeleton2D& b);
/// The same pose with left and right exchanged (left_eye <-> right_eye, ...).
Skeleton2D Mirrored(const Skeleton2D& pose);

/// Suppresses duplicate poses, strongest first: a pose is dropped when its PoseOks with a kept
/// pose, or with that pose's mirror, exceeds `max_oks` (the same person found twice by the
/// decoder, at two scales, in part, or left/right mirrored).
std::vector<Skeleton2D> SuppressDuplicatePoses(std::vector<Skeleton2D> poses, double max_oks);

class PoseNetEstimator final : public PoseEstimator2D {
public:
    /// Loads the model. Throws percept::Error when it is missing or unreadable (the message
    /// names the file and scripts/fetch-models.sh) or when an input size is invalid.
    explicit PoseNetEstimator(PoseNetConfig config = {});
    ~PoseNetEstimator() override;

    std::vector<Skeleton2D> Estimate(const ColorImage& rgb) override;
    std::string Name() const override { return "posenet"; }

    /// The forward pass alone at one input size (for benchmarks and tests). `scale` and
    /// `pad_x`, `pad_y` (input pixels) map input pixels back: image = (input − pad) / scale.
    PoseNetOutputs Forward(const ColorImage& rgb, int input_size);
    struct Placement {
        double scale_x = 1, scale_y = 1, pad_x = 0, pad_y = 0;
    };
    /// Where the image lies in a square input of `input_size` (letterboxed or squashed).
    Placement PlacementFor(int width, int height, int input_size) const;
    const PoseNetConfig& config() const { return config_; }

private:
    struct Impl;
    PoseNetConfig config_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::pose
