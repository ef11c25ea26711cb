// The oracle estimator's error model.
#include "TestSupport.hpp"

#include "percept/pose/Oracle.hpp"

#include <cmath>

namespace percept::test {
namespace {

CameraTruthFrame Truth(int people) {
    CameraTruthFrame f;
    for (int p = 0; p < people; ++p) {
        PersonProjection pp;
        pp.id = 10 + p;
        for (int j = 0; j < kNumCocoJoints; ++j) {
            pp.joints[j].pixel = {100.0 + 150 * p + 3 * j, 80.0 + 10 * j};
            pp.joints[j].state = JointProjection::kVisible;
        }
        f.people.push_back(pp);
    }
    return f;
}

TEST(Oracle, NoiseAndMissesFollowTheConfig) {
    pose::OracleConfig c;
    c.false_detections_per_frame = 0;
    c.swap_probability = 0;
    pose::OracleEstimator oracle(c);
    const auto truth = Truth(2);
    double sq = 0;
    int n = 0, reported = 0, total = 0;
    for (int f = 0; f < 500; ++f) {
        const auto out = oracle.Detect(truth, 640, 480);
        ASSERT_EQ(out.size(), 2u);
        for (const auto& s : out) {
            const auto& t = truth.people[s.id - 10];
            for (int j = 0; j < kNumCocoJoints; ++j) {
                ++total;
                if (!s.joints[j].valid) continue;
                ++reported;
                sq += (s.joints[j].pixel - t.joints[j].pixel).squaredNorm();
                n += 2;
            }
        }
    }
    EXPECT_NEAR(std::sqrt(sq / n), c.pixel_sigma_px, 0.1);
    EXPECT_NEAR(1.0 - double(reported) / total, c.miss_probability, 0.01);
}

TEST(Oracle, OccludedOutsideSwapsAndPhantoms) {
    auto truth = Truth(1);
    for (int j = 5; j < kNumCocoJoints; ++j) truth.people[0].joints[j].state = JointProjection::kOccluded;
    truth.people[0].joints[0].state = JointProjection::kOutside;
    pose::OracleConfig c;
    c.occluded_report_probability = 0;
    c.miss_probability = 0;
    c.false_detections_per_frame = 0;
    pose::OracleEstimator hidden(c);
    // Only eyes and ears (4 joints) remain: exactly min_joints.
    const auto out = hidden.Detect(truth, 640, 480);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].CountValid(), 4);
    EXPECT_FALSE(out[0][Joint::kNose].valid);
    c.min_joints = 5;
    EXPECT_TRUE(pose::OracleEstimator(c).Detect(truth, 640, 480).empty());

    pose::OracleConfig s;
    s.swap_probability = 1;
    s.miss_probability = 0;
    s.pixel_sigma_px = 0;
    s.false_detections_per_frame = 0;
    const auto full = Truth(1);
    const auto swapped = pose::OracleEstimator(s).Detect(full, 640, 480);
    ASSERT_EQ(swapped.size(), 1u);
    EXPECT_EQ(swapped[0][Joint::kLeftWrist].pixel, full.people[0].joints[Index(Joint::kRightWrist)].pixel);

    pose::OracleConfig p;
    p.false_detections_per_frame = 2.0;
    pose::OracleEstimator ph(p);
    int phantoms = 0;
    for (int f = 0; f < 200; ++f)
        for (const auto& sk : ph.Detect(full, 640, 480)) phantoms += sk.id < 0;
    EXPECT_GT(phantoms, 150);  // about 2 per frame, minus those that fall off the image
}

TEST(Oracle, EstimateNeedsTruthAndIsSeeded) {
    pose::OracleEstimator a, b;
    EXPECT_ERROR_CONTAINS(a.Estimate(ColorImage{}), "no ground truth");
    const auto truth = Truth(2);
    a.SetTruth(truth, 640, 480);
    b.SetTruth(truth, 640, 480);
    const auto ra = a.Estimate(ColorImage{});
    const auto rb = b.Estimate(ColorImage{});
    ASSERT_EQ(ra.size(), rb.size());
    for (std::size_t i = 0; i < ra.size(); ++i)
        for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(ra[i].joints[j].pixel, rb[i].joints[j].pixel);
    EXPECT_ERROR_CONTAINS(a.Estimate(ColorImage{}), "no ground truth");  // one truth, one answer
    pose::OracleConfig bad;
    bad.miss_probability = 1.5;
    EXPECT_ERROR_CONTAINS(pose::OracleEstimator{bad}, "probabilities");
}

// The calibrated error model: noise relative to the person's height (shoulders to ankles
// here span 110 px: joints 5..16 at y = 80 + 10 j), gross errors, whole people missed.
TEST(Oracle, RelativeNoiseGrossErrorsAndMissedPeople) {
    pose::OracleConfig c;
    c.pixel_sigma_px = 0;
    c.miss_probability = 0;
    c.swap_probability = 0;
    c.false_detections_per_frame = 0;
    c.relative_sigma.fill(0.02);
    c.relative_sigma[Index(Joint::kLeftHip)] = 0.05;
    c.gross_error_probability = 0.1;
    c.gross_error_rel = 0.5;
    c.person_miss_probability = 0.2;
    pose::OracleEstimator oracle(c);
    const auto truth = Truth(1);
    const double size = 10.0 * (16 - 5);
    double sq = 0, sq_hip = 0;
    int n = 0, n_hip = 0, gross = 0, total = 0, people = 0;
    const int frames = 4000;
    for (int f = 0; f < frames; ++f) {
        const auto out = oracle.Detect(truth, 640, 480);
        people += static_cast<int>(out.size());
        for (const auto& s : out)
            for (int j = 0; j < kNumCocoJoints; ++j) {
                if (!s.joints[j].valid) continue;
                ++total;
                const double e2 = (s.joints[j].pixel - truth.people[0].joints[j].pixel).squaredNorm();
                if (std::sqrt(e2) > 0.3 * size) {  // 0.5 size off, noise 0.02-0.05: never confused
                    ++gross;
                    continue;
                }
                if (j == Index(Joint::kLeftHip)) sq_hip += e2, n_hip += 2;
                else sq += e2, n += 2;
            }
    }
    EXPECT_NEAR(std::sqrt(sq / n), 0.02 * size, 0.05 * 0.02 * size);
    EXPECT_NEAR(std::sqrt(sq_hip / n_hip), 0.05 * size, 0.1 * 0.05 * size);
    EXPECT_NEAR(double(gross) / total, 0.1, 0.01);
    EXPECT_NEAR(double(people) / frames, 0.8, 0.02);
    pose::OracleConfig bad;
    bad.relative_sigma[3] = -0.1;
    EXPECT_ERROR_CONTAINS(pose::OracleEstimator{bad}, "relative_sigma");
    bad = {};
    bad.person_miss_probability = 2;
    EXPECT_ERROR_CONTAINS(pose::OracleEstimator{bad}, "probabilities");
}

}  // namespace
}  // namespace percept::test
