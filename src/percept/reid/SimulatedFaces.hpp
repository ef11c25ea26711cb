#pragma once
/// Face descriptors for the simulator's people, whose rendered bodies have no faces.
///
/// Each identity gets a centre, and each face seen a descriptor around it, so that pairs are as
/// far apart as the real crops measure with the real descriptor (FaceLikelihood's defaults,
/// fitted on faces_bbt_dev and bald_guys.jpg: same person 0.423 on average, different people
/// 0.825): in 128 dimensions, Gaussian noise of sd s per component puts two faces about
/// sqrt(2 * 128) * s apart, so s_face = 0.423 / 16 and s_centre = sqrt((0.825 / 16)^2 - s_face^2).
/// A face is produced where a real detector would find one: the nose and both eyes visible (a
/// frontal face), within range, and large enough in the image.

#include "percept/core/GroundTruth.hpp"
#include "percept/core/Intrinsics.hpp"
#include "percept/core/Random.hpp"
#include "percept/core/Track.hpp"

#include <cstdint>
#include <vector>

namespace percept::reid {

struct SimulatedFacesConfig {
    std::uint64_t seed = 1;          ///< the identities' centres
    double face_sigma = 0.423 / 16;  ///< per component, around the centre
    double centre_sigma = 0.0443;    ///< per component, between identities
    double max_range_m = 4.5;        ///< farther faces are not found
    /// The eyes must be this far apart in the color image, where a face detector would look
    /// (px): faces of ~20 px (about 2.5 eye distances), which dlib's HOG detector finds with the
    /// image doubled twice and CNN face detectors find as they are. With a Kinect v2's color
    /// registered at 512x424 (fx 365), that is faces within about 2.9 m.
    double min_eye_distance_px = 8;
};

class SimulatedFaces {
public:
    explicit SimulatedFaces(const SimulatedFacesConfig& config = {}) : config_(config) {}

    /// The identity's centre (the same for every camera and run with one seed).
    FaceDescriptor Centre(std::int64_t identity) const;
    /// One face of the identity: the centre plus noise drawn from `rng`.
    FaceDescriptor Sample(std::int64_t identity, Rng& rng) const;
    /// The faces one camera sees in one frame: per person whose face is visible, its centre in
    /// the camera frame (from the nose's pixel and depth, through `intrinsics`, the truth's
    /// pixels) and a sample. `color_scale`: color-image pixels per truth pixel (e.g. color fx /
    /// depth fx), for the size test.
    std::vector<FaceObservation> Observe(const CameraTruthFrame& truth, const Intrinsics& intrinsics, double color_scale,
                                         Rng& rng) const;

    const SimulatedFacesConfig& config() const { return config_; }

private:
    SimulatedFacesConfig config_;
};

}  // namespace percept::reid
