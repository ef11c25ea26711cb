#include "percept/core/JointModel.hpp"
#include "percept/core/Skeleton.hpp"

#include "TestSupport.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>

#include <random>
#include <set>

namespace percept {
namespace {

TEST(JointModel, NamesRoundTripAndFollowCocoOrder) {
    EXPECT_EQ(JointName(Joint::kNose), "nose");
    EXPECT_EQ(JointName(Joint::kRightAnkle), "right_ankle");
    EXPECT_EQ(Index(Joint::kRightAnkle), 16);
    EXPECT_EQ(Index(Joint::kChest), kNumCocoJoints);
    for (int i = 0; i < kNumJoints; ++i) {
        const auto j = static_cast<Joint>(i);
        EXPECT_EQ(JointFromName(JointName(j)), j);
    }
    EXPECT_FALSE(JointFromName("tail").has_value());
}

TEST(JointModel, MirrorSwapsSidesAndIsAnInvolution) {
    EXPECT_EQ(Mirror(Joint::kLeftWrist), Joint::kRightWrist);
    EXPECT_EQ(Mirror(Joint::kRightEar), Joint::kLeftEar);
    EXPECT_EQ(Mirror(Joint::kNose), Joint::kNose);
    EXPECT_EQ(Mirror(Joint::kChest), Joint::kChest);
    for (int i = 0; i < kNumJoints; ++i) {
        const auto j = static_cast<Joint>(i);
        EXPECT_EQ(Mirror(Mirror(j)), j);
        const std::string name(JointName(j)), mirrored(JointName(Mirror(j)));
        if (name.rfind("left_", 0) == 0) {
            EXPECT_EQ(mirrored, "right_" + name.substr(5));
        }
    }
}

TEST(JointModel, BonesFormATreeRootedAtTheChest) {
    std::set<Joint> children;
    for (const auto& [parent, child] : Bones()) {
        EXPECT_TRUE(children.insert(child).second) << "joint with two parents";
        EXPECT_NE(child, Joint::kChest);
    }
    EXPECT_EQ(children.size(), static_cast<std::size_t>(kNumJoints - 1));
}

TEST(Skeleton2D, ChestIsTheShoulderMidpoint) {
    Skeleton2D s;
    s[Joint::kLeftShoulder] = {{100, 200}, 0.9f, true};
    s[Joint::kRightShoulder] = {{140, 210}, 0.6f, true};
    s.DeriveChest();
    ASSERT_TRUE(s[Joint::kChest].valid);
    EXPECT_EQ(s[Joint::kChest].pixel, Eigen::Vector2d(120, 205));
    EXPECT_FLOAT_EQ(s[Joint::kChest].score, 0.6f);
    EXPECT_EQ(s.CountValid(), 3);
    s[Joint::kRightShoulder].valid = false;
    s.DeriveChest();
    EXPECT_FALSE(s[Joint::kChest].valid);
}

TEST(Skeleton3D, TransformKeepsCovariancesSymmetricPositiveDefinite) {
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0, 1);
    Skeleton3D s;
    for (Joint3D& j : s.joints) {
        const Eigen::Matrix3d a = Eigen::Matrix3d::NullaryExpr([&] { return n(rng); });
        j.covariance = a * a.transpose() + 1e-3 * Eigen::Matrix3d::Identity();
        j.position = Eigen::Vector3d::NullaryExpr([&] { return n(rng); });
        j.valid = true;
        j.confidence = 1;
    }
    s.DeriveChest();
    const Isometry3d T = MakeTransform({1, 2, 3}, Eigen::Quaterniond(0.3, 0.5, -0.2, 0.7));
    const Skeleton3D w = s.Transformed(T);
    for (int i = 0; i < kNumJoints; ++i) {
        const Eigen::Matrix3d& c = w.joints[i].covariance;
        EXPECT_LT((c - c.transpose()).norm(), 1e-12);
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c);
        EXPECT_GT(es.eigenvalues().minCoeff(), 0);
        // Eigenvalues are invariant under rotation.
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es0(s.joints[i].covariance);
        EXPECT_LT((es.eigenvalues() - es0.eigenvalues()).norm(), 1e-9);
        EXPECT_LT((w.joints[i].position - T * s.joints[i].position).norm(), 1e-12);
    }
    // The chest of the transformed skeleton equals the transformed chest.
    Skeleton3D again = w;
    again.DeriveChest();
    EXPECT_LT((again[Joint::kChest].position - w[Joint::kChest].position).norm(), 1e-12);
}

}  // namespace
}  // namespace percept

namespace percept {
namespace {

TEST(Skeleton, DropNonFiniteJointsCountsAndInvalidatesOnlyThose) {
    Skeleton3D s;
    s[Joint::kNose] = {{0, 0, 1}, Eigen::Matrix3d::Identity(), 1.f, true};
    s[Joint::kLeftEye] = {{NAN, 0, 1}, Eigen::Matrix3d::Identity(), 1.f, true};
    s[Joint::kRightEye] = {{0, 0, 1}, Eigen::Matrix3d::Constant(INFINITY), 1.f, true};
    s[Joint::kLeftEar] = {{NAN, NAN, NAN}, Eigen::Matrix3d::Identity(), 1.f, false};  // already invalid: not counted
    Skeleton3D positions_only = s;
    EXPECT_EQ(positions_only.DropNonFiniteJoints(false), 1);
    EXPECT_TRUE(positions_only[Joint::kRightEye].valid);
    EXPECT_EQ(s.DropNonFiniteJoints(true), 2);
    EXPECT_FALSE(s[Joint::kRightEye].valid);
    EXPECT_TRUE(s[Joint::kNose].valid);
    Skeleton2D p;
    p[Joint::kNose] = {{1, 2}, 1.f, true};
    p[Joint::kLeftEye] = {{INFINITY, 2}, 1.f, true};
    EXPECT_EQ(p.DropNonFiniteJoints(), 1);
    EXPECT_EQ(p.CountValid(), 1);
}

TEST(Skeleton, MeanPositionOfValidFiniteJoints) {
    Skeleton3D s;
    EXPECT_FALSE(s.MeanPosition().has_value());
    s[Joint::kLeftEye] = {{1, 0, 2}, Eigen::Matrix3d::Identity(), 1.f, true};
    s[Joint::kRightEye] = {{3, 0, 2}, Eigen::Matrix3d::Identity(), 1.f, true};
    s[Joint::kLeftEar] = {{NAN, 0, 2}, Eigen::Matrix3d::Identity(), 1.f, true};     // not finite: left out
    s[Joint::kRightEar] = {{100, 0, 2}, Eigen::Matrix3d::Identity(), 1.f, false};  // invalid: left out
    s[Joint::kLeftHip] = {{0, 6, 0}, Eigen::Matrix3d::Identity(), 1.f, true};
    EXPECT_TRUE(s.MeanPosition({Joint::kLeftEye, Joint::kRightEye, Joint::kLeftEar, Joint::kRightEar})->isApprox(Eigen::Vector3d(2, 0, 2)));
    EXPECT_TRUE(s.MeanPosition()->isApprox(Eigen::Vector3d(4.0 / 3, 2, 4.0 / 3)));
    EXPECT_FALSE(s.MeanPosition({Joint::kNose, Joint::kRightEar}).has_value());
}

}  // namespace
}  // namespace percept
