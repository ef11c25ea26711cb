#include "percept/core/Transform.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <random>

namespace percept {
namespace {

Isometry3d RandomPose(std::mt19937& rng) {
    std::normal_distribution<double> n(0, 1);
    const Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    return MakeTransform({n(rng), n(rng), n(rng)}, q);
}

TEST(Transform, InverseComposesToIdentity) {
    std::mt19937 rng(3);
    for (int i = 0; i < 100; ++i) {
        const Isometry3d T = RandomPose(rng);
        EXPECT_TRUE((T * T.inverse()).isApprox(Isometry3d::Identity(), 1e-12));
        EXPECT_TRUE(IsRotation(T.linear()));
        const Eigen::Vector3d p(1, 2, 3);
        EXPECT_LT((T.inverse() * (T * p) - p).norm(), 1e-12);
    }
}

TEST(Transform, FromMatrixRoundTripsAndRejectsNonRigid) {
    std::mt19937 rng(4);
    const Isometry3d T = RandomPose(rng);
    EXPECT_TRUE(TransformFromMatrix(T.matrix()).isApprox(T, 1e-12));
    Eigen::Matrix4d scaled = T.matrix();
    scaled.topLeftCorner<3, 3>() *= 1.1;
    EXPECT_ERROR_CONTAINS(TransformFromMatrix(scaled), "not orthonormal");
    Eigen::Matrix4d mirrored = Eigen::Matrix4d::Identity();
    mirrored(0, 0) = -1;
    EXPECT_ERROR_CONTAINS(TransformFromMatrix(mirrored), "determinant 1");
    Eigen::Matrix4d bad_row = T.matrix();
    bad_row(3, 0) = 0.5;
    EXPECT_ERROR_CONTAINS(TransformFromMatrix(bad_row), "last row");
    Eigen::Matrix4d nan = T.matrix();
    nan(0, 3) = NAN;
    EXPECT_ERROR_CONTAINS(TransformFromMatrix(nan), "non-finite");
}

TEST(Transform, MakeTransformRejectsZeroQuaternion) {
    EXPECT_ERROR_CONTAINS(MakeTransform({0, 0, 0}, Eigen::Quaterniond(0, 0, 0, 0)), "zero norm");
}

TEST(Transform, InterpolateEndsAndMidpoint) {
    std::mt19937 rng(5);
    const Isometry3d a = RandomPose(rng), b = RandomPose(rng);
    EXPECT_TRUE(Interpolate(a, b, 0).isApprox(a, 1e-9));
    EXPECT_TRUE(Interpolate(a, b, 1).isApprox(b, 1e-9));
    const Isometry3d m = Interpolate(a, b, 0.5);
    EXPECT_NEAR(RotationDistance(a, m), RotationDistance(m, b), 1e-9);
    EXPECT_NEAR(TranslationDistance(a, m), TranslationDistance(m, b), 1e-9);
}

TEST(Transform, PlanarPoseRotatesAboutZ) {
    const Isometry3d T = PlanarPose(1, 2, M_PI / 2);
    const Eigen::Vector3d p = T * Eigen::Vector3d(1, 0, 0.5);
    EXPECT_LT((p - Eigen::Vector3d(1, 3, 0.5)).norm(), 1e-12);
}

}  // namespace
}  // namespace percept
