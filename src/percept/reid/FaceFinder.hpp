#pragma once
/// Faces in an image: dlib's HOG + linear SVM frontal face detector (built into libdlib, no
/// model file), dlib's 68-point landmark predictor (shape_predictor_68_face_landmarks.dat,
/// Debian's libdlib-data) and dlib's alignment of the face to the 150x150 chip its metric
/// ResNet was trained on (get_face_chip_details with 0.25 padding, extract_image_chip): the
/// pipeline dlib's own face recognition example uses, in front of reid::FaceEmbedder.

#include "percept/core/Image.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace percept::reid {

/// A rectangle in image pixels (x, y of the top-left corner).
struct PixelBox {
    int x = 0, y = 0, width = 0, height = 0;
};

struct FoundFace {
    PixelBox box;          ///< the detector's box
    double score = 0;      ///< the detector's SVM margin (0 is its own threshold)
    std::array<Eigen::Vector2f, 68> landmarks{};  ///< iBUG 300-W order, image pixels
    ColorImage chip;       ///< the aligned 150x150 RGB chip
};

struct FaceFinderConfig {
    /// dlib's 68-point landmark model (Debian: libdlib-data).
    std::string landmark_model = "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";
    /// Times the image is doubled before detection: the detector's smallest face is ~80 px, so
    /// 1 finds faces down to ~40 px (dlib's examples use 1).
    int upsample = 1;
    double min_score = 0.0;  ///< detections below this SVM margin are dropped (dlib's default 0)
};

/// Not safe to call concurrently on one finder (dlib's detector keeps scratch state); use one
/// finder per thread.
class FaceFinder {
public:
    /// Loads the landmark model. Throws percept::Error naming the file when it is missing or
    /// not a dlib shape predictor.
    explicit FaceFinder(const FaceFinderConfig& config = {});
    FaceFinder(FaceFinder&&) noexcept;
    FaceFinder& operator=(FaceFinder&&) noexcept;
    ~FaceFinder();

    /// Every face in `image` (RGB), strongest first; with `region`, only inside it (clipped to
    /// the image), e.g. a person's head region. Coordinates are the whole image's.
    std::vector<FoundFace> Find(const ColorImage& image, const std::optional<PixelBox>& region = std::nullopt) const;

    /// The aligned chip of a face given its 68 landmarks (image pixels).
    ColorImage Chip(const ColorImage& image, const std::array<Eigen::Vector2f, 68>& landmarks) const;

    const FaceFinderConfig& config() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Intersection over union of two boxes.
double BoxIou(const PixelBox& a, const PixelBox& b);

}  // namespace percept::reid
