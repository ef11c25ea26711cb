#pragma once
/// Faces in an image: a face detector, either face-api's SSD MobileNet v1 (reid::SsdFaceDetector,
/// the default: it finds turned and small faces that HOG misses, docs/results-faces.md) or
/// dlib's HOG + linear SVM frontal face detector (built into libdlib, no model file); dlib's
/// 68-point landmark predictor (shape_predictor_68_face_landmarks.dat,
/// Debian's libdlib-data) and dlib's alignment of the face to the 150x150 chip its metric
/// ResNet was trained on (get_face_chip_details with 0.25 padding, extract_image_chip): the
/// pipeline dlib's own face recognition example uses, in front of reid::FaceEmbedder.

#include "percept/core/Image.hpp"
#include "percept/reid/PixelBox.hpp"
#include "percept/reid/SsdFaceDetector.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace percept::reid {

struct FoundFace {
    PixelBox box;          ///< the detector's box
    double score = 0;      ///< HOG: the SVM margin (0 is its own threshold); SSD: the probability
    std::array<Eigen::Vector2f, 68> landmarks{};  ///< iBUG 300-W order, image pixels
    ColorImage chip;       ///< the aligned 150x150 RGB chip
};

enum class FaceDetectorKind { kSsd, kHog };
const char* ToString(FaceDetectorKind kind);
/// "ssd" or "hog"; throws percept::Error naming the accepted values.
FaceDetectorKind ParseFaceDetectorKind(const std::string& name);

struct FaceFinderConfig {
    FaceDetectorKind detector = FaceDetectorKind::kSsd;
    /// dlib's 68-point landmark model (Debian: libdlib-data).
    std::string landmark_model = "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";
    /// Times the image is doubled before detection: the detector's smallest face is ~80 px, so
    /// 1 finds faces down to ~40 px (dlib's examples use 1).
    int upsample = 1;
    double min_score = 0.0;  ///< HOG detections below this SVM margin are dropped (dlib's default 0)
    /// HOG in a region: the region is resized so that the face it is expected to hold (the
    /// region's face fraction, see Find) is this many pixels wide, and searched without
    /// `upsample`: just above the detector's 80 px window. A large region costs less, a small
    /// one is enlarged as doubling would. 0: the region as it is, with `upsample`.
    int hog_region_face_px = 90;
    /// SSD on whole images (face-api's settings: 512 input, score 0.5).
    SsdFaceDetectorConfig ssd{};
    /// SSD's input size for a region: a head region holds one face of known rough size, so a
    /// small input finds it at a fraction of the 512 input's cost.
    int ssd_region_input_size = 160;
    /// SSD sees a window around the region, sized so that the face the region is expected to
    /// hold is this many pixels wide in the network input, and keeps the faces whose centre
    /// lies in the region. Measured on sample3.jpg's three faces (mean score over input sizes
    /// 96 to 224): 0.6–0.97 at 30 px, 0.96–0.98 at 40 px, 0.93–0.97 at 50 px, 0.75–0.90 at
    /// 60 px, 0.29–0.45 at 70 px (between the first two layers' anchors), 0.2–0.86 at 80 px.
    /// The window also gives the network the context around the face it was trained with.
    double ssd_region_face_px = 40;
    /// SSD's box to the box dlib's landmark predictor was trained on (HOG's square box): the
    /// centre moved down by this fraction of the box height, the side this times sqrt(w h).
    /// Fitted on the 19 faces both detectors find in face-api's six sample photos (0.085,
    /// 0.981; the x offset, -0.034 +- 0.093, is left at 0); on the 66 faces both find in
    /// faces_dlib the same fit gives 0.082 and 0.952.
    double ssd_box_shift_down = 0.085;
    double ssd_box_side = 0.98;
    /// With SSD, a whole image (no region) in which SSD finds no face is searched by HOG too:
    /// SSD, trained on scenes, misses the face of a tight face crop (1 of faces_bbt_dev's 20
    /// crops found, HOG 20), the kind of photo people enrol with. Head regions are not: there a
    /// miss is usually a head turned away, and HOG would only add its cost.
    bool ssd_hog_fallback = true;
};

/// A face's width over the side of a head region from the head joints (2.2x their spread; the
/// SSD boxes of the six sample photos' faces span 0.34–0.47 of MoveNet's regions).
constexpr double kJointRegionFaceFraction = 0.45;
/// ... over the side of the 0.2 m square above a person's top: a 0.16 m wide face.
constexpr double kTopRegionFaceFraction = 0.8;

/// Not safe to call concurrently on one finder (the detectors keep scratch state); use one
/// finder per thread.
class FaceFinder {
public:
    /// Loads the landmark model (and SSD's weights). Throws percept::Error naming the file when
    /// it is missing or not a dlib shape predictor (or not SSD's weights).
    explicit FaceFinder(const FaceFinderConfig& config = {});
    FaceFinder(FaceFinder&&) noexcept;
    FaceFinder& operator=(FaceFinder&&) noexcept;
    ~FaceFinder();

    /// Every face in `image` (RGB), strongest first; with `region`, only inside it (clipped to
    /// the image), e.g. a person's head region. Coordinates are the whole image's.
    /// `face_fraction`: the width of the face a region is expected to hold over the region's
    /// longer side (kJointRegionFaceFraction for HeadRegionFromJoints, kTopRegionFaceFraction
    /// for HeadRegionFromTop); it sets the scale at which the region is searched.
    std::vector<FoundFace> Find(const ColorImage& image, const std::optional<PixelBox>& region = std::nullopt,
                                double face_fraction = kJointRegionFaceFraction) const;

    /// The aligned chip of a face given its 68 landmarks (image pixels).
    ColorImage Chip(const ColorImage& image, const std::array<Eigen::Vector2f, 68>& landmarks) const;

    const FaceFinderConfig& config() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::reid
