#include "percept/fall/FallPipeline.hpp"

#include <algorithm>
#include <chrono>

namespace percept::fall {

FallPipeline::FallPipeline(FallDetector detector, std::optional<MapVerifier> map, ValidatorConfig validator)
    : detector_(std::move(detector)), map_(std::move(map)), validator_(validator) {}

FallPipeline::Step FallPipeline::Process(const PointCloud& cloud, const Isometry3d& T_floor_cam,
                                         const Isometry3d& T_map_floor, Stamp stamp) {
    Step step;
    const Stamp period = FromSeconds(validator_.config().period_s);
    if (!started_) next_ = stamp + period, last_ = stamp, started_ = true;
    while (stamp >= next_) {
        const std::vector<ConfirmedFall> falls = validator_.Validate(next_);
        step.confirmed.insert(step.confirmed.end(), falls.begin(), falls.end());
        next_ += period;
    }
    last_ = std::max(last_, stamp);
    ++frames_;
    const auto t0 = std::chrono::steady_clock::now();
    step.result = detector_.Detect(cloud, T_floor_cam);
    step.detect_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& c : step.result.candidates) {
        if (!c.accepted) continue;
        ++step.detections;
        const Eigen::Vector3d p_map = T_map_floor * c.position;
        if (map_ && map_->Check(p_map) != MapVerdict::kFree) {
            ++step.map_rejected;
            continue;
        }
        validator_.Add({p_map, stamp, c.score});
    }
    detections_ += step.detections, map_rejected_ += step.map_rejected;
    return step;
}

std::vector<ConfirmedFall> FallPipeline::Finish() {
    if (!started_) return {};
    return validator_.Validate(std::max(last_, next_));
}

}  // namespace percept::fall
