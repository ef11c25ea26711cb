// Frontal view, virtual depth image and ICP on synthetic clouds with known answers.
#include "TestSupport.hpp"

#include "percept/core/Random.hpp"
#include "percept/fusion/FrontalView.hpp"
#include "percept/fusion/Icp.hpp"

#include <cmath>

namespace percept::fusion {
namespace {

// An upright elliptic cylinder (a torso-like body) 0.45 m wide along `axis_deg`, 0.25 m deep,
// 1.7 m tall at (x, y), with feet that reach `toe_m` forward of the legs towards `facing_deg`.
std::vector<Eigen::Vector3f> Body(double x, double y, double axis_deg, double facing_deg, double toe_m = 0.12) {
    std::vector<Eigen::Vector3f> pts;
    const double a = axis_deg * M_PI / 180, f = facing_deg * M_PI / 180;
    const Eigen::Vector2d ax(std::cos(a), std::sin(a)), fw(std::cos(f), std::sin(f));
    for (double z = 0.2; z < 1.7; z += 0.02)
        for (double t = 0; t < 2 * M_PI; t += 0.05) {
            const Eigen::Vector2d p = Eigen::Vector2d(x, y) + 0.225 * std::cos(t) * ax + 0.125 * std::sin(t) * Eigen::Vector2d(-ax.y(), ax.x());
            pts.emplace_back(float(p.x()), float(p.y()), float(z));
        }
    for (double s = -0.04; s < toe_m; s += 0.01)  // the feet, at the floor
        for (double w = -0.15; w <= 0.15; w += 0.02) {
            const Eigen::Vector2d p = Eigen::Vector2d(x, y) + s * fw + w * ax;
            pts.emplace_back(float(p.x()), float(p.y()), 0.05f);
        }
    return pts;
}

double AngleDeg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / M_PI;
}

TEST(FrontalView, TurnsThePersonToFaceTheVirtualCameraWithTheSignResolved) {
    // The shoulder line along 30°: the person faces 120° or -60°; the velocity says which.
    for (double facing : {120.0, -60.0}) {
        const auto pts = Body(2.0, -1.0, 30, facing);
        FacingHints hints;
        hints.velocity = Eigen::Vector2d(std::cos(facing * M_PI / 180), std::sin(facing * M_PI / 180)) * 0.8;
        hints.use_feet = false;
        const auto f = FrontalTransform(pts, hints);
        ASSERT_TRUE(f);
        EXPECT_EQ(f->cue, FacingCue::kVelocity);
        EXPECT_LT(AngleDeg(f->facing, *hints.velocity), 1.0);
        // After M, the facing direction is -y and the centroid sits on the z axis.
        const Eigen::Vector3d facing_after = f->T_frontal_world.linear() * Eigen::Vector3d(f->facing.x(), f->facing.y(), 0);
        EXPECT_NEAR(facing_after.y(), -1.0, 1e-9);
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (const auto& p : pts) c += f->T_frontal_world * p.cast<double>();
        c /= static_cast<double>(pts.size());
        EXPECT_NEAR(c.x(), 0, 1e-6);
        EXPECT_NEAR(c.y(), 0, 1e-6);
        EXPECT_GT(f->elongation, 1.5);
    }
}

TEST(FrontalView, TheFeetTellTheFrontWhenThePersonStandsStill) {
    for (double facing : {10.0, 190.0}) {
        const auto pts = Body(0.0, 0.0, facing + 90, facing);
        const auto f = FrontalTransform(pts, FacingHints{});
        ASSERT_TRUE(f);
        EXPECT_EQ(f->cue, FacingCue::kFeet);
        EXPECT_LT(AngleDeg(f->facing, {std::cos(facing * M_PI / 180), std::sin(facing * M_PI / 180)}), 1.0);
    }
    // Slow velocity is ignored; the previous facing comes before the feet.
    auto pts = Body(0.0, 0.0, 90, 0, -0.04);  // no toes: the feet cue stays silent
    FacingHints hints;
    hints.velocity = Eigen::Vector2d(-0.1, 0);
    hints.previous = Eigen::Vector2d(-1, 0.2);
    const auto f = FrontalTransform(pts, hints);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->cue, FacingCue::kPrevious);
    EXPECT_LT(AngleDeg(f->facing, *hints.previous), 1e-6);  // the direction itself, not the axis' normal
    hints.direction_from_cue = false;
    const auto g = FrontalTransform(pts, hints);
    ASSERT_TRUE(g);
    EXPECT_LT(g->facing.x(), -0.99);  // the normal of the axis on the previous side
}

TEST(FrontalView, TheMotionCentreIsTheLegsAndIgnoresARaisedArm) {
    auto pts = Body(1.0, 2.0, 90, 0);
    const auto still = MotionCentre(pts, Isometry3d::Identity());
    ASSERT_TRUE(still);
    for (double s = 0.2; s < 0.7; s += 0.01)  // an arm raised forward at shoulder height
        for (double z = 1.3; z < 1.4; z += 0.01) pts.emplace_back(float(1.0 + s), 2.0f, float(z));
    const auto raised = MotionCentre(pts, Isometry3d::Identity());
    ASSERT_TRUE(raised);
    EXPECT_LT((*raised - *still).norm(), 1e-6);
    const auto whole = MotionCentre(pts, Isometry3d::Identity(), 10.0);  // every point: the arm pulls it
    EXPECT_GT((*whole - *still).norm(), 0.02);
    // Legs hidden (only points above 1 m): the centre of what is seen; the camera frame is
    // taken to the world first.
    std::vector<Eigen::Vector3f> upper;
    for (const auto& p : Body(1.0, 2.0, 90, 0))
        if (p.z() > 1.0f) upper.push_back(p - Eigen::Vector3f(0, 0, 5));
    Isometry3d T = Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0, 0, 5);
    const auto up = MotionCentre(upper, T);
    ASSERT_TRUE(up);
    EXPECT_LT((*up - Eigen::Vector2d(1.0, 2.0)).norm(), 0.01);
    EXPECT_FALSE(MotionCentre(std::vector<Eigen::Vector3f>(3, Eigen::Vector3f::Constant(NAN)), T));
}

TEST(FrontalView, FacingMemorySmoothsTheVelocityAndKeepsTheFacingAcrossShortGaps) {
    FacingMemory m;
    FacingHints h = AdvanceFacing(m, {0, 0}, 10.0);
    EXPECT_FALSE(h.velocity);  // one position: no velocity yet
    for (int k = 1; k <= 20; ++k) h = AdvanceFacing(m, {0.1 * k, 0}, 10.0 + 0.1 * k);  // 1 m/s along +x
    ASSERT_TRUE(h.velocity);
    EXPECT_NEAR(h.velocity->x(), 1.0, 1e-6);
    EXPECT_NEAR(h.velocity->y(), 0.0, 1e-9);
    // A one-frame jump (an arm, a bend) moves the smoothed velocity by less than itself.
    h = AdvanceFacing(m, {2.0, 0.1}, 12.1);
    EXPECT_LT(h.velocity->y(), 0.6);
    FrontalFrame f;
    f.cue = FacingCue::kVelocity;
    f.facing = {1, 0};
    RememberFacing(m, f);
    f.cue = FacingCue::kNone;  // an undecided facing is not remembered
    f.facing = {0, 1};
    RememberFacing(m, f);
    // Lost for 1 s: the velocity starts again, the facing is kept.
    h = AdvanceFacing(m, {2.5, 0.1}, 13.1);
    EXPECT_FALSE(h.velocity);
    ASSERT_TRUE(h.previous);
    EXPECT_NEAR(h.previous->x(), 1.0, 1e-12);
    // Lost for longer than keep_facing_s: forgotten.
    h = AdvanceFacing(m, {2.5, 0.1}, 16.0);
    EXPECT_FALSE(h.previous);
    // Time going back (a replayed recording) restarts everything.
    RememberFacing(m, FrontalFrame{.facing = {1, 0}, .cue = FacingCue::kPrevious});
    h = AdvanceFacing(m, {2.5, 0.1}, 15.0);
    EXPECT_FALSE(h.velocity);
    EXPECT_FALSE(h.previous);
    // NaN positions change nothing.
    FacingMemory fresh;
    h = AdvanceFacing(fresh, {NAN, 0}, 1.0);
    EXPECT_FALSE(fresh.started);
}

TEST(FrontalView, TooFewPointsGiveNoFrontalView) {
    std::vector<Eigen::Vector3f> pts(10, Eigen::Vector3f(1, 1, 1));
    pts.push_back(Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
    EXPECT_FALSE(FrontalTransform(pts, FacingHints{}));
    EXPECT_FALSE(FrontalTransform({}, FacingHints{}));
}

TEST(VirtualImage, ZBufferedWithHolesFilledButTheSilhouetteNotGrown) {
    const Intrinsics K(64, 48, 50, 50, 31.5, 23.5);
    VirtualViewConfig c;
    c.hole_fill_px = 2;
    // A 20x20 px patch of points at 2 m with one empty pixel inside, and a nearer point
    // in front of one of them.
    std::vector<Eigen::Vector3f> pts;
    std::vector<std::uint8_t> labels;
    for (int v = 10; v < 30; ++v)
        for (int u = 20; u < 40; ++u) {
            if (u == 30 && v == 20) continue;  // a hole
            pts.emplace_back((u - 31.5f) * 2.0f / 50, (v - 23.5f) * 2.0f / 50, 2.0f);
            labels.push_back(5);
        }
    pts.emplace_back((25 - 31.5f) * 1.5f / 50, (15 - 23.5f) * 1.5f / 50, 1.5f);
    labels.push_back(9);
    VirtualImage img;
    RenderDepth(pts, labels, K, Isometry3d::Identity(), c, img);
    EXPECT_FLOAT_EQ(img.depth(25, 15), 1.5f);
    EXPECT_EQ(img.labels(25, 15), 9);
    EXPECT_FLOAT_EQ(img.depth(30, 20), 2.0f);  // filled from a neighbour
    EXPECT_EQ(img.labels(30, 20), 5);
    EXPECT_EQ(img.filled, 1u);
    EXPECT_FLOAT_EQ(img.depth(19, 20), c.far_m);  // outside the patch: not grown
    EXPECT_FLOAT_EQ(img.depth(40, 20), c.far_m);
    EXPECT_EQ(img.x0, 20);
    EXPECT_EQ(img.x1, 39);
}

TEST(VirtualImage, TheVirtualCameraLooksHorizontallyAtThePersonsFront) {
    const Isometry3d T = VirtualCameraPose(VirtualViewConfig{});
    EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);   // optical axis +y
    EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);   // image down = -z
    EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
    EXPECT_NEAR(T.translation().y(), -3.0, 1e-12);
}

// A curved, non-degenerate surface (a half cylinder with a bump) for ICP.
std::vector<Eigen::Vector3f> Surface() {
    std::vector<Eigen::Vector3f> pts;
    for (double z = 0.3; z < 1.6; z += 0.015)
        for (double t = -1.4; t < 1.4; t += 0.03) {
            const double r = 0.2 + 0.05 * std::exp(-((z - 1.0) * (z - 1.0) + t * t) / 0.05);
            pts.emplace_back(float(r * std::sin(t)), float(-r * std::cos(t)), float(z));
        }
    return pts;
}

std::vector<Eigen::Vector3f> Moved(const std::vector<Eigen::Vector3f>& pts, const Isometry3d& T) {
    std::vector<Eigen::Vector3f> out;
    for (const auto& p : pts) out.push_back((T * p.cast<double>()).cast<float>());
    return out;
}

TEST(Icp, RecoversASmallCalibrationErrorBothWays) {
    const auto target = Surface();
    Isometry3d T = Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180, Eigen::Vector3d(0.3, 0.2, 1).normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.03, -0.02, 0.01);
    const auto source = Moved(target, T);
    for (bool plane : {true, false}) {
        IcpConfig c;
        c.point_to_plane = plane;
        c.voxel_m = 0.02;
        const IcpResult r = AlignIcp(source, target, c);
        ASSERT_TRUE(r.accepted()) << ToString(r.status);
        const Isometry3d err = r.T_target_source * T;  // identity when exact
        EXPECT_LE(r.iterations, 30);
        EXPECT_LT(r.rmse_m, r.initial_rmse_m);
        if (plane) {  // point-to-plane converges within the 30 iterations
            EXPECT_LT(err.translation().norm(), 0.005);
            EXPECT_LT(Eigen::AngleAxisd(err.linear()).angle() * 180 / M_PI, 0.5);
        } else {  // point-to-point creeps along smooth surfaces: closer, not there
            EXPECT_LT(err.translation().norm(), T.translation().norm());
        }
    }
}

TEST(Icp, RefusesWhatTheCalibrationCouldNotHaveLeftAndTooLittle) {
    const auto target = Surface();
    Isometry3d far = Isometry3d::Identity();
    far.translation() = Eigen::Vector3d(0.0, 0.0, 0.25);  // slides along the cylinder's axis
    IcpConfig c;
    c.max_correspondence_m = 0.3;
    const IcpResult r = AlignIcp(Moved(target, far), target, c);
    EXPECT_FALSE(r.accepted());
    EXPECT_TRUE(r.T_target_source.isApprox(Isometry3d::Identity()));
    const std::vector<Eigen::Vector3f> few(5, Eigen::Vector3f(0, 0, 1));
    EXPECT_EQ(AlignIcp(few, target).status, IcpStatus::kTooFewPoints);
    std::vector<Eigen::Vector3f> nan(500, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
    EXPECT_EQ(AlignIcp(nan, target).status, IcpStatus::kTooFewPoints);
    // Two clouds that do not touch: no pairs within the correspondence distance.
    Isometry3d away = Isometry3d::Identity();
    away.translation() = Eigen::Vector3d(2, 0, 0);
    EXPECT_EQ(AlignIcp(Moved(target, away), target).status, IcpStatus::kTooLittleOverlap);
}

TEST(Icp, VoxelDownsampleKeepsOneCentroidPerCell) {
    const std::vector<Eigen::Vector3f> pts = {{0.01f, 0.01f, 0.01f}, {0.02f, 0.02f, 0.02f}, {0.51f, 0, 0},
                                              Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN())};
    const auto ds = VoxelDownsample(pts, 0.1);
    ASSERT_EQ(ds.size(), 2u);
    EXPECT_NEAR(ds[0].x(), 0.015f, 1e-6);
    EXPECT_NEAR(ds[1].x(), 0.51f, 1e-6);
}

}  // namespace
}  // namespace percept::fusion
