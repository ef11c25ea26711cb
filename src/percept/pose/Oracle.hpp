#pragma once
/// The oracle 2D pose estimator for simulations: projects the ground-truth joints of a camera
/// frame and corrupts them with a configurable error model, so that everything downstream (lift,
/// association, tracking) can be measured against truth with errors like a real CNN's.

#include "percept/core/GroundTruth.hpp"
#include "percept/core/Time.hpp"
#include "percept/pose/PoseEstimator2D.hpp"

#include <array>
#include <cstdint>
#include <memory>

namespace percept::pose {

struct OracleConfig {
    double pixel_sigma_px = 2.0;         ///< Gaussian noise on every reported joint
    double miss_probability = 0.05;      ///< a visible joint is not reported
    double occluded_report_probability = 0.3;  ///< an occluded joint is still reported (a guess)
    double occluded_sigma_px = 8.0;      ///< ... with this much noise
    double swap_probability = 0.02;      ///< a person's left and right sides swapped in a frame
    /// Noise that scales with the person's size in the image, as a real detector's does: per
    /// COCO-17 joint, the standard deviation per axis as a fraction of the height of the box
    /// of the person's projected body joints (shoulders to ankles), added in quadrature to
    /// pixel_sigma_px. All zero (the default): pixel_sigma_px alone.
    std::array<double, kNumCocoJoints> relative_sigma{};
    double gross_error_probability = 0;  ///< a reported joint is far off (a limb on the background) ...
    double gross_error_rel = 0.2;        ///< ... by this fraction of the person's size, in a random direction
    double person_miss_probability = 0;  ///< a whole person is not detected in a view
    double false_detections_per_frame = 0.02;  ///< mean of a Poisson number of phantom people
    int min_joints = 4;                  ///< people with fewer reported joints are not detected
    /// When the result reaches the master after capture: camera i (network order) takes
    /// latency_ns + i * latency_step_ns. The pipeline delivers outputs in that arrival order.
    Stamp latency_ns = 0;
    Stamp latency_step_ns = 0;
    float visible_score = 0.9f;          ///< scores given to reported joints
    float occluded_score = 0.4f;
    std::uint64_t seed = 1;              ///< the error stream; fixed seed → same errors
};

class OracleEstimator final : public PoseEstimator2D {
public:
    explicit OracleEstimator(OracleConfig config = {});
    ~OracleEstimator() override;

    /// The truth the next Estimate() reports from (one camera's projections of one frame), and
    /// the image size. Estimate() throws percept::Error without it.
    void SetTruth(const CameraTruthFrame& truth, int width, int height);
    /// The people of the truth set by SetTruth, corrupted. The image is not looked at; it may
    /// be empty.
    std::vector<Skeleton2D> Estimate(const ColorImage& rgb) override;
    std::string Name() const override { return "oracle"; }

    /// The corrupted people of one truth frame (what Estimate() returns after SetTruth).
    std::vector<Skeleton2D> Detect(const CameraTruthFrame& truth, int width, int height);
    Stamp latency_ns() const { return config_.latency_ns; }

private:
    struct Impl;
    OracleConfig config_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace percept::pose
