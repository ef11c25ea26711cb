// Triangulation of joints from calibrated RGB-only views.
#include "TestSupport.hpp"

#include "percept/pose/Triangulation.hpp"

#include <random>

namespace percept::test {
namespace {

// A camera at `eye` looking at `target` (z forward, y down, x right in the image).
Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
    const Eigen::Vector3d z = (target - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Isometry3d T = Isometry3d::Identity();
    T.linear().col(0) = x;
    T.linear().col(1) = y;
    T.linear().col(2) = z;
    T.translation() = eye;
    return T;
}

std::vector<pose::CalibratedView> Ring(int n) {
    std::vector<pose::CalibratedView> views;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n + 0.3;
        pose::CalibratedView v;
        v.intrinsics = Intrinsics(1280, 720, 900, 900, 640, 360, {0.05, -0.02, 0, 0, 0, 0, 0, 0});
        v.T_world_cam = LookAt({4 * std::cos(a), 4 * std::sin(a), 2.5}, {0, 0, 1});
        views.push_back(v);
    }
    return views;
}

Eigen::Vector2d ProjectWorld(const pose::CalibratedView& v, const Eigen::Vector3d& p) {
    return v.intrinsics.Project(v.T_world_cam.inverse() * p);
}

TEST(Triangulation, RecoversPointsFromNoisyViews) {
    const auto views = Ring(4);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    std::normal_distribution<double> noise(0, 1.0);
    double sum = 0;
    for (int i = 0; i < 200; ++i) {
        const Eigen::Vector3d p(u(rng), u(rng), 1 + 0.8 * u(rng));
        std::vector<pose::Observation> obs;
        for (int v = 0; v < 4; ++v)
            obs.push_back({v, ProjectWorld(views[v], p) + Eigen::Vector2d(noise(rng), noise(rng)), 1.0});
        const auto t = pose::TriangulatePoint(views, obs);
        ASSERT_TRUE(t);
        sum += (t->position - p).norm();
        EXPECT_EQ(t->views_used, 4);
        EXPECT_LT(t->rms_error_px, 3.0);
    }
    std::cout << "mean error with 1 px noise, 4 views: " << sum / 200 * 1000 << " mm\n";
    EXPECT_LT(sum / 200, 0.01);
}

TEST(Triangulation, ExactWithoutNoiseAndDistortionHandled) {
    const auto views = Ring(2);
    const Eigen::Vector3d p(0.3, -0.2, 1.4);
    const auto t = pose::TriangulatePoint(views, {{0, ProjectWorld(views[0], p)}, {1, ProjectWorld(views[1], p)}});
    ASSERT_TRUE(t);
    EXPECT_LT((t->position - p).norm(), 1e-6);
}

TEST(Triangulation, OneWrongViewIsRejected) {
    const auto views = Ring(4);
    const Eigen::Vector3d p(0.1, 0.2, 1.2);
    std::vector<pose::Observation> obs;
    for (int v = 0; v < 4; ++v) obs.push_back({v, ProjectWorld(views[v], p), 1.0});
    obs[2].pixel += Eigen::Vector2d(60, -40);  // another person's joint
    const auto t = pose::TriangulatePoint(views, obs);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->views_used, 3);
    EXPECT_LT((t->position - p).norm(), 1e-4);
}

TEST(Triangulation, TooFewViewsOrBadInputGiveNothing) {
    const auto views = Ring(3);
    const Eigen::Vector3d p(0, 0, 1);
    EXPECT_FALSE(pose::TriangulatePoint(views, {{0, ProjectWorld(views[0], p)}}));
    EXPECT_FALSE(pose::TriangulatePoint(views, {{0, ProjectWorld(views[0], p)},
                                                {1, Eigen::Vector2d(std::nan(""), 3)}}));
    EXPECT_ERROR_CONTAINS(pose::TriangulatePoint(views, {{5, Eigen::Vector2d(1, 1)}}), "view 5");
}

TEST(Triangulation, SkeletonJointsNeedTwoViews) {
    const auto views = Ring(3);
    std::vector<Skeleton2D> sk(3);
    const Eigen::Vector3d nose(0, 0, 1.7), lsh(0.2, 0, 1.45), rsh(-0.2, 0, 1.45);
    for (int v = 0; v < 3; ++v) {
        sk[v][Joint::kNose] = {ProjectWorld(views[v], nose), 0.9f, true};
        sk[v][Joint::kLeftShoulder] = {ProjectWorld(views[v], lsh), 0.8f, true};
        sk[v][Joint::kRightShoulder] = {ProjectWorld(views[v], rsh), 0.8f, true};
    }
    sk[0][Joint::kLeftWrist] = {Eigen::Vector2d(600, 400), 0.9f, true};  // seen once only
    const auto s = pose::TriangulateSkeleton(views, sk);
    EXPECT_TRUE(s[Joint::kNose].valid);
    EXPECT_LT((s[Joint::kNose].position - nose).norm(), 1e-6);
    EXPECT_TRUE(s[Joint::kChest].valid);
    EXPECT_LT((s[Joint::kChest].position - 0.5 * (lsh + rsh)).norm(), 1e-6);
    EXPECT_FALSE(s[Joint::kLeftWrist].valid);
    EXPECT_ERROR_CONTAINS(pose::TriangulateSkeleton(views, {sk[0]}), "3 views but 1 skeletons");
}

// The covariance is calibrated: with pixel noise of the sigma it assumes, the normalized
// estimation error squared (NEES, e^T Sigma^-1 e) averages 3, the chi-square mean for 3 dof.
// Over 600 trials the mean of chi-square(3) samples lies within 3 +- 1.96 sqrt(6 / 600) = 3 +- 0.2
// (95 %); the bounds allow a little more for the robust weights and the lens model.
TEST(Triangulation, CovarianceIsCalibratedNees) {
    for (int n_views : {2, 4}) {
        const auto views = Ring(n_views);
        pose::TriangulationConfig c;
        std::mt19937 rng(7 + n_views);
        std::uniform_real_distribution<double> u(-1, 1);
        std::normal_distribution<double> noise(0, c.pixel_sigma_px);  // score 1: the assumed sigma
        double nees = 0;
        int n = 0;
        for (int i = 0; i < 600; ++i) {
            const Eigen::Vector3d p(u(rng), u(rng), 1 + 0.8 * u(rng));
            std::vector<pose::Observation> obs;
            for (int v = 0; v < n_views; ++v)
                obs.push_back({v, ProjectWorld(views[v], p) + Eigen::Vector2d(noise(rng), noise(rng)), 1.0});
            const auto r = pose::TriangulatePoint(views, obs, c);
            if (!r || r->views_used != n_views) continue;
            const Eigen::Vector3d e = r->position - p;
            nees += e.dot(r->covariance.ldlt().solve(e));
            ++n;
        }
        ASSERT_GT(n, 550) << n_views << " views";
        std::cout << n_views << " views: mean NEES " << nees / n << " over " << n << " points\n";
        EXPECT_NEAR(nees / n, 3.0, 0.35) << n_views << " views: the covariance is " << (nees / n > 3 ? "over" : "under")
                                         << "confident";
    }
}

}  // namespace
}  // namespace percept::test
