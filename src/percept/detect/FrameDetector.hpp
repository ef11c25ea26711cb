#pragma once
/// The people detector on one camera's frames: the depth image to an organized cloud, the
/// classifier's image (color, else stretched IR), detection against a given or estimated floor.
/// What a camera node runs and `percept detect` runs, wired once.

#include "percept/core/Frame.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/PointCloud.hpp"
#include "percept/detect/ClassifierImage.hpp"
#include "percept/detect/PeopleDetector.hpp"

#include <memory>
#include <optional>

namespace percept::cloud {
class CloudGenerator;
}

namespace percept::detect {

class FrameDetector {
public:
    /// `depth`: the depth intrinsics, `depth_unit_m` metres per count; the cloud keeps depth up
    /// to config.max_range_m. `image`: which image the classifier reads (kNone: none).
    FrameDetector(const Intrinsics& depth, double depth_unit_m, PeopleDetectorConfig config,
                  std::shared_ptr<const PersonClassifier> classifier, ImageKind image);
    ~FrameDetector();
    FrameDetector(FrameDetector&&) noexcept;
    FrameDetector& operator=(FrameDetector&&) noexcept;

    /// Detects in the frame's depth, or in `cloud` when given (organized on the depth
    /// intrinsics). `ground` as PeopleDetector::Detect (nullopt: estimated). A depth image of
    /// another size than the intrinsics is status kNoDepth.
    DetectResult Detect(const Frame& frame, const std::optional<Plane>& ground, const PointCloud* cloud = nullptr);
    /// The cloud the last Detect made from the frame's depth (empty when a cloud was given).
    const PointCloud& cloud() const { return cloud_; }
    /// The classifier's image of the last frame (empty without one).
    const ByteImage& image() const { return image_; }
    ImageKind image_kind() const { return kind_; }
    const PersonClassifier* classifier() const { return classifier_.get(); }

private:
    Intrinsics depth_;
    std::unique_ptr<cloud::CloudGenerator> generator_;
    PeopleDetector detector_;
    std::shared_ptr<const PersonClassifier> classifier_;
    ImageKind kind_;
    PointCloud cloud_;
    Image<std::uint8_t> buffer_;
    ByteImage image_;
};

}  // namespace percept::detect
