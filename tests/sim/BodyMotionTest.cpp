#include "percept/sim/Body.hpp"
#include "percept/sim/Motion.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <set>

namespace percept::sim {
namespace {

double Bone(const Skeleton3D& s, Joint a, Joint b) { return (s[a].position - s[b].position).norm(); }

TEST(Body, StandingProportionsFollowStature) {
    for (double h : {1.5, 1.75, 1.95}) {
        BodyShape shape;
        shape.height_m = h;
        const BodyState b = Pose(shape, StandingPose({0, 0}, 0));
        EXPECT_NEAR(b.head_top.z(), h, 0.04 * h) << h;  // stature within 4 %
        EXPECT_NEAR(b.lowest_z, 0.0, 1e-9);
        EXPECT_NEAR(b.joints[Joint::kLeftShoulder].position.z(), 0.818 * h, 0.03 * h);
        EXPECT_NEAR(b.joints[Joint::kLeftHip].position.z(), 0.53 * h, 0.03 * h);
        EXPECT_LT(b.joints[Joint::kLeftAnkle].position.z(), 0.06 * h);
        EXPECT_EQ(b.joints.CountValid(), kNumJoints);
        // Facing +x: the person's left is +y.
        EXPECT_GT(b.joints[Joint::kLeftShoulder].position.y(), b.joints[Joint::kRightShoulder].position.y());
        EXPECT_GT(b.joints[Joint::kNose].position.x(), b.joints[Joint::kLeftEar].position.x());
    }
}

TEST(Body, BoneLengthsDoNotChangeWithPose) {
    const BodyShape shape = BodyShape::Random(5);
    const BodyState a = Pose(shape, StandingPose({1, 2}, 0.3));
    const Motion m(Script{{0, 0}, 0, {{Action::Kind::kWalk, 1, {{4, 0}, {4, 3}}, {1.2}, {}},
                                      {Action::Kind::kSit, 3, {}, {}, {}},
                                      {Action::Kind::kFall, 1, {}, {}, LyingPose::kCurled}}});
    for (double t = 0; t < m.EndTime(); t += 0.37) {
        const BodyState b = Pose(shape, m.At(t).pose);
        for (const auto& [p, c] : Bones()) {
            if (p == Joint::kChest) continue;  // derived joint
            EXPECT_NEAR(Bone(a.joints, p, c), Bone(b.joints, p, c), 1e-9) << JointName(p) << "-" << JointName(c) << " t=" << t;
        }
        EXPECT_NEAR(b.lowest_z, 0.0, 1e-9);  // always touching the floor
    }
}

TEST(Body, LyingPosesAreLowAndLabelledOnBothSides) {
    const BodyShape shape;
    for (LyingPose kind : {LyingPose::kBack, LyingPose::kFront, LyingPose::kSide, LyingPose::kCurled, LyingPose::kSpread}) {
        const BodyState b = Pose(shape, LyingBodyPose({2, 2}, 0.5, kind));
        for (const Joint3D& j : b.joints.joints) EXPECT_LT(j.position.z(), 0.6) << LyingPoseName(kind);
        std::set<BodyPart> parts;
        for (const BodyShapePart& p : b.parts) {
            parts.insert(p.part);
            if (p.right_part != BodyPart::kNone) parts.insert(p.right_part);
            if (p.end_part != BodyPart::kNone) parts.insert(p.end_part);
        }
        EXPECT_EQ(parts.size(), static_cast<std::size_t>(kNumBodyParts)) << LyingPoseName(kind);
    }
    EXPECT_EQ(BodyPartName(BodyPart::kKneeRight), "knee_right");
}

TEST(Motion, WalksThePathAtTheGivenSpeeds) {
    Script s;
    s.start = {0, 0};
    s.actions = {{Action::Kind::kWalk, 0, {{3, 0}, {3, 4}}, {1.0, 2.0}, {}}, {Action::Kind::kStand, 2, {}, {}, {}}};
    const Motion m(s);
    EXPECT_NEAR(m.EndTime(), 3.0 + 2.0 + 2.0, 1e-9);
    EXPECT_LT((m.At(1.5).position - Eigen::Vector2d(1.5, 0)).norm(), 1e-9);
    EXPECT_LT((m.At(4.0).position - Eigen::Vector2d(3, 2)).norm(), 1e-9);
    EXPECT_LT((m.At(6.0).position - Eigen::Vector2d(3, 4)).norm(), 1e-9);
    EXPECT_EQ(m.At(6.0).activity, Action::Kind::kStand);
    EXPECT_NEAR(m.At(1.0).heading_rad, 0.0, 1e-9);
    EXPECT_NEAR(m.At(4.5).heading_rad, M_PI / 2, 1e-9);
    // Legs swing while walking.
    EXPECT_GT(std::abs(m.At(1.3).pose.left.hip_flex) + std::abs(m.At(1.6).pose.left.hip_flex), 0.1);
}

TEST(Motion, FallLieAndLeave) {
    Script s;
    s.start = {2, 2};
    s.actions = {{Action::Kind::kLeave, 3, {}, {}, {}}, {Action::Kind::kStand, 1, {}, {}, {}},
                 {Action::Kind::kFall, 0, {}, {}, LyingPose::kFront}, {Action::Kind::kLie, 5, {}, {}, {}}};
    const Motion m(s);
    EXPECT_FALSE(m.At(1.0).present);
    EXPECT_TRUE(m.At(3.5).present);
    EXPECT_FALSE(m.At(3.5).fallen);
    EXPECT_FALSE(m.At(4.1).fallen);
    EXPECT_TRUE(m.At(4.0 + kFallDurationS).fallen);
    EXPECT_TRUE(m.At(100).fallen);  // held after the end
    EXPECT_LT((m.At(8).position - Eigen::Vector2d(2.6, 2)).norm(), 1e-9);  // fell forwards
}

TEST(Motion, ImpossibleScriptsAreRejected) {
    auto make = [](std::vector<Action> a) { return Script{{0, 0}, 0, std::move(a)}; };
    EXPECT_ERROR_CONTAINS(Motion(make({{Action::Kind::kLie, 2, {}, {}, {}}})), "'lie' must follow a fall");
    EXPECT_ERROR_CONTAINS(Motion(make({{Action::Kind::kFall, 0, {}, {}, {}}, {Action::Kind::kWalk, 0, {{1, 1}}, {1.0}, {}}})),
                          "cannot walk");
    EXPECT_ERROR_CONTAINS(Motion(make({{Action::Kind::kWalk, 0, {{1, 1}}, {9.0}, {}}})), "walking speed 9");
    EXPECT_ERROR_CONTAINS(Motion(make({{Action::Kind::kWalk, 0, {}, {1.0}, {}}})), "needs waypoints");
    EXPECT_ERROR_CONTAINS(Motion(make({{Action::Kind::kStand, -1, {}, {}, {}}})), "duration must be > 0");
    EXPECT_ERROR_CONTAINS(Motion(make({{Action::Kind::kWalk, 0, {{1, 1}, {2, 2}}, {1.0, 1.0, 1.0}, {}}})),
                          "one per path segment");
}

}  // namespace
}  // namespace percept::sim
