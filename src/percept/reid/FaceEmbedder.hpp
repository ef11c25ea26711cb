#pragma once
/// The 128-D face descriptor: dlib's metric-learning ResNet (dlib_face_recognition_resnet_model_v1,
/// 99.38 % on LFW) as face-api ships its weights (@vladmandic/face-api 1.7.15,
/// model/face_recognition_model: a bare weights manifest, 117 uint8-quantized tensors), built
/// layer by layer in OpenCV DNN and checked against face-api's own TF.js output
/// (tests/reid/FaceEmbedderTest.cpp).
///
/// The network (face-api's FaceRecognitionNet, dlib's documented metric net):
///   conv 7x7/2 valid (32) -> max pool 3x3/2 valid -> 3 residual blocks (32)
///   -> down (64) + 3 blocks -> down (128) + 2 blocks -> down (256) + 2 blocks -> down (256)
///   -> global average pool -> fully connected 256 -> 128 (no bias).
/// Every conv is conv + bias, then a per-channel affine scale, then ReLU except the second conv
/// of a block. A residual block adds its input; a down block's shortcut is a 2x2/2 average pool,
/// zero-padded to the new channel count, and when the strided conv's output is one smaller than
/// the pool's, that output is zero-padded at the bottom and the right.
///
/// Input: an RGB face chip of any size, padded to a square (centred, black), resized to 150x150
/// with TF1's bilinear resampling (no half-pixel centres, as tf.image.resizeBilinear with
/// alignCorners false), then (x - [122.782, 117.001, 104.298]) / 255.

#include "percept/core/Image.hpp"
#include "percept/core/Track.hpp"

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace percept::reid {

constexpr int kFaceChipSize = 150;
using FaceEmbedding = FaceDescriptor;  // core's type, so that node outputs can carry it
constexpr int kEmbeddingSize = static_cast<int>(std::tuple_size_v<FaceEmbedding>);

/// Euclidean distance between two descriptors (dlib's and face-api's metric: the same person
/// is typically below 0.6).
float EmbeddingDistance(const FaceEmbedding& a, const FaceEmbedding& b);

struct FaceEmbedderConfig {
    /// The weights manifest, via nn::FindModelFile (models/ folders) unless absolute.
    std::string model = "face-api/face_recognition_model-weights_manifest.json";
    int threads = 0;  ///< OpenCV threads, process-wide (as nn::NetworkConfig); 0: unchanged
};

class FaceEmbedder {
public:
    /// Loads the weights and builds the network. Throws percept::Error naming the file: missing,
    /// truncated, a tensor missing or of the wrong shape.
    explicit FaceEmbedder(const FaceEmbedderConfig& config = {});
    FaceEmbedder(FaceEmbedder&&) noexcept;
    FaceEmbedder& operator=(FaceEmbedder&&) noexcept;
    ~FaceEmbedder();

    /// The descriptor of one face chip (RGB, any size >= 1x1; an aligned 150x150 chip is used
    /// as it is).
    FaceEmbedding Embed(const ColorImage& chip);
    /// The descriptors of several chips in one forward pass (the chips are not copied).
    std::vector<FaceEmbedding> Embed(const std::vector<const ColorImage*>& chips);

    /// The network input of one chip: 3 x 150 x 150 floats, planar RGB (exposed for tests).
    static std::vector<float> Preprocess(const ColorImage& chip);

    const std::filesystem::path& model_file() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::reid
