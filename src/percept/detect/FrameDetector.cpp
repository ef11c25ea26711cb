#include "percept/detect/FrameDetector.hpp"

#include "percept/cloud/CloudGenerator.hpp"

namespace percept::detect {

namespace {
cloud::CloudConfig CloudFor(double depth_unit_m, const PeopleDetectorConfig& config) {
    cloud::CloudConfig cc;
    cc.depth_unit_m = depth_unit_m;
    cc.max_range_m = config.max_range_m;
    return cc;
}
}  // namespace

FrameDetector::FrameDetector(const Intrinsics& depth, double depth_unit_m, PeopleDetectorConfig config,
                             std::shared_ptr<const PersonClassifier> classifier, ImageKind image)
    : depth_(depth),
      generator_(std::make_unique<cloud::CloudGenerator>(depth, CloudFor(depth_unit_m, config))),
      detector_(depth, config, classifier),
      classifier_(std::move(classifier)),
      kind_(image) {}

FrameDetector::~FrameDetector() = default;
FrameDetector::FrameDetector(FrameDetector&&) noexcept = default;
FrameDetector& FrameDetector::operator=(FrameDetector&&) noexcept = default;

DetectResult FrameDetector::Detect(const Frame& frame, const std::optional<Plane>& ground, const PointCloud* cloud) {
    image_ = ByteImage();
    if (!cloud) {
        if (frame.depth.empty() || frame.depth.width() != depth_.width() || frame.depth.height() != depth_.height()) {
            DetectResult r;
            r.status = DetectStatus::kNoDepth;
            return r;
        }
        generator_->Process(frame.depth, nullptr, nullptr, cloud_);
        cloud = &cloud_;
    }
    ClassifierImage(frame, kind_, buffer_, image_);
    return detector_.Detect(*cloud, image_.empty() ? nullptr : &image_, ground);
}

}  // namespace percept::detect
