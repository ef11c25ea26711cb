// Simulated face descriptors: their distances are those of the real crops, and faces come only
// where a detector would find them.
#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/SimulatedFaces.hpp"

#include <gtest/gtest.h>

namespace percept::test {
namespace {

TEST(SimulatedFaces, DistancesMatchTheRealCrops) {
    const reid::SimulatedFaces faces;
    Rng rng(9);
    double same = 0, diff = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
        same += reid::EmbeddingDistance(faces.Sample(i, rng), faces.Sample(i, rng)) / n;
        diff += reid::EmbeddingDistance(faces.Sample(i, rng), faces.Sample(i + n, rng)) / n;
    }
    // The shipped likelihood's means (faces_bbt_dev + bald_guys.jpg): 0.423 and 0.825.
    EXPECT_NEAR(same, 0.423, 0.02);
    EXPECT_NEAR(diff, 0.825, 0.03);
    EXPECT_EQ(faces.Centre(5), faces.Centre(5));
    EXPECT_NE(faces.Centre(5), reid::SimulatedFaces(reid::SimulatedFacesConfig{2}).Centre(5));
}

PersonProjection Frontal(std::int64_t id, double eye_distance_px, double depth_m) {
    PersonProjection p;
    p.id = id;
    auto set = [&](Joint j, double x, double y) { p.joints[Index(j)] = {Eigen::Vector2d(x, y), depth_m, JointProjection::kVisible}; };
    set(Joint::kNose, 320, 200);
    set(Joint::kLeftEye, 320 + eye_distance_px / 2, 190);
    set(Joint::kRightEye, 320 - eye_distance_px / 2, 190);
    return p;
}

TEST(SimulatedFaces, OnlyFrontalNearAndLargeEnoughFacesAreSeen) {
    const reid::SimulatedFaces faces;
    const Intrinsics k(640, 480, 500, 500, 319.5, 239.5);
    Rng rng(1);
    CameraTruthFrame t;
    t.people = {Frontal(1, 12, 2.0), Frontal(2, 12, 6.0), Frontal(3, 5, 2.0), Frontal(4, 12, 2.0), Frontal(5, 12, 2.0)};
    t.people[3].joints[Index(Joint::kLeftEye)].state = JointProjection::kOccluded;  // in profile
    t.people[4].fallen = true;
    const auto seen = faces.Observe(t, k, 1.0, rng);
    ASSERT_EQ(seen.size(), 1u);
    EXPECT_NEAR(seen[0].head_cam.z(), 2.0, 1e-9);
    EXPECT_NEAR(seen[0].head_cam.x(), (320 - 319.5) * 2.0 / 500, 1e-9);
    EXPECT_LT(reid::EmbeddingDistance(seen[0].descriptor, faces.Centre(1)), 0.5);
    // The 5 px eyes are 10 px in a color image twice as large.
    EXPECT_EQ(faces.Observe(t, k, 2.0, rng).size(), 2u);
}

}  // namespace
}  // namespace percept::test
