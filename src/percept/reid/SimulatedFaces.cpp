#include "percept/reid/SimulatedFaces.hpp"

namespace percept::reid {

FaceDescriptor SimulatedFaces::Centre(std::int64_t identity) const {
    Rng rng(SubSeed(config_.seed, 0xface, static_cast<std::uint64_t>(identity)));
    FaceDescriptor c;
    for (auto& v : c) v = static_cast<float>(rng.Gaussian(0, config_.centre_sigma));
    return c;
}

FaceDescriptor SimulatedFaces::Sample(std::int64_t identity, Rng& rng) const {
    FaceDescriptor f = Centre(identity);
    for (auto& v : f) v += static_cast<float>(rng.Gaussian(0, config_.face_sigma));
    return f;
}

std::vector<FaceObservation> SimulatedFaces::Observe(const CameraTruthFrame& truth, const Intrinsics& intrinsics,
                                                     double color_scale, Rng& rng) const {
    std::vector<FaceObservation> out;
    for (const PersonProjection& p : truth.people) {
        const auto& nose = p.joints[Index(Joint::kNose)];
        const auto& le = p.joints[Index(Joint::kLeftEye)];
        const auto& re = p.joints[Index(Joint::kRightEye)];
        if (p.id < 0 || p.fallen) continue;
        if (nose.state != JointProjection::kVisible || le.state != JointProjection::kVisible ||
            re.state != JointProjection::kVisible)
            continue;  // turned away, in profile or occluded
        if (!(nose.depth_m > 0.1 && nose.depth_m <= config_.max_range_m)) continue;
        if (color_scale * (le.pixel - re.pixel).norm() < config_.min_eye_distance_px) continue;
        out.push_back({intrinsics.Unproject(nose.pixel, nose.depth_m), Sample(p.id, rng)});
    }
    return out;
}

}  // namespace percept::reid
