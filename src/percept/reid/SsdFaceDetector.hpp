#pragma once
/// face-api's SSD MobileNet v1 face detector (@vladmandic/face-api 1.7.15,
/// model/ssd_mobilenetv1_model: a bare weights manifest, fetched at setup), built layer by layer
/// in OpenCV DNN and checked against face-api's own TF.js output (tests/reid/SsdFaceDetectorTest.cpp).
///
/// The network (face-api's SsdMobilenetv1, TF's ssd_mobilenet_v1 feature extractor):
///   conv 3x3/2 (32) -> 13 pairs of depthwise 3x3 (batch norm, eps 0.001) and pointwise 1x1,
///   strided at pairs 2, 4, 6 and 12; every conv clipped to [0, 6];
///   extra layers: 1x1 (256) -> 3x3/2 (512) -> 1x1 (128) -> 3x3/2 (256) -> 1x1 (128) -> 3x3/2 (256)
///   -> 1x1 (64) -> 3x3/2 (128);
///   box and class predictors (1x1 convs) on pair 11, pair 13 and the four strided extras:
///   3 anchors a cell on the first, 6 on the others; 5118 anchors at 512x512.
/// Scores are the sigmoid of the second class output; boxes decode against the anchors with
/// the scales (10, 10, 5, 5); greedy non-maximum suppression at IoU 0.5 as face-api's.
///
/// Input: the image padded to a square at the bottom and right (black), resized to
/// input_size x input_size with TF1's bilinear resampling, then x / 127.5 - 1. face-api uses
/// 512; other multiples of 32 run the same weights on anchors regenerated for the grids of that
/// size (SsdAnchors: each layer's anchors keep their size in pixels), which reproduce the
/// shipped 512 anchors. A smaller input suits a head region, where the face is large.

#include "percept/core/Image.hpp"
#include "percept/reid/PixelBox.hpp"

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace percept::reid {

struct SsdFaceDetectorConfig {
    /// The weights manifest, via nn::FindModelFile (models/ folders) unless absolute.
    std::string model = "face-api/ssd_mobilenetv1_model-weights_manifest.json";
    int input_size = 512;         ///< face-api's; a multiple of 32 in [64, 1024]
    double min_confidence = 0.5;  ///< face-api's default
    double iou_threshold = 0.5;   ///< face-api's non-maximum suppression
    int max_results = 100;        ///< face-api's default
};

/// A detection: the box in image pixels (not rounded) and the network's score in (0, 1).
struct SsdFace {
    double x = 0, y = 0, width = 0, height = 0;
    double score = 0;
    PixelBox Rounded() const;
};

/// The anchors ([ymin, xmin, ymax, xmax], relative) for an input of `input_size`: on that
/// size's grids, each layer's anchor shapes those of `shipped` (the 5118 of 512) in pixels.
std::vector<std::array<float, 4>> SsdAnchors(int input_size, const std::vector<std::array<float, 4>>& shipped);

/// Not safe to call concurrently on one detector (one cv::dnn::Net); use one per thread.
class SsdFaceDetector {
public:
    /// Loads the weights and builds the network. Throws percept::Error naming the file: missing,
    /// truncated, a tensor missing or of the wrong shape, anchors that are not the 5118 expected;
    /// or a bad config value.
    explicit SsdFaceDetector(const SsdFaceDetectorConfig& config = {});
    SsdFaceDetector(SsdFaceDetector&&) noexcept;
    SsdFaceDetector& operator=(SsdFaceDetector&&) noexcept;
    ~SsdFaceDetector();

    /// The faces in `image` (RGB), strongest first; with `region`, only inside it (clipped to
    /// the image: the region is what the network sees). Coordinates are the whole image's.
    std::vector<SsdFace> Detect(const ColorImage& image, const std::optional<PixelBox>& region = std::nullopt);

    /// Every anchor's score and decoded box ([ymin, xmin, ymax, xmax] relative to the padded
    /// square), before suppression (exposed for tests).
    struct Raw {
        std::vector<float> scores;
        std::vector<std::array<float, 4>> boxes;
    };
    Raw Forward(const ColorImage& image, const std::optional<PixelBox>& region = std::nullopt);

    /// The anchors ([ymin, xmin, ymax, xmax], relative) the network's outputs decode against at
    /// `input_size`: the shipped ones at 512, regenerated otherwise.
    const std::vector<std::array<float, 4>>& anchors() const;
    /// The shipped 512x512 anchors (Output/extra_dim).
    const std::vector<std::array<float, 4>>& shipped_anchors() const;
    const SsdFaceDetectorConfig& config() const;
    const std::filesystem::path& model_file() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::reid
