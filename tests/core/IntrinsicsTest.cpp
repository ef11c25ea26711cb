#include "percept/core/Intrinsics.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <random>

namespace percept {
namespace {

Intrinsics RandomIntrinsics(std::mt19937& rng, bool distortion) {
    std::uniform_real_distribution<double> f(200, 1200), c(-20, 20), k(-0.2, 0.2), p(-0.01, 0.01);
    const int w = 640, h = 480;
    Intrinsics::Distortion d{};
    if (distortion) d = {k(rng), k(rng) * 0.5, p(rng), p(rng), k(rng) * 0.2, 0, 0, 0};
    return Intrinsics(w, h, f(rng), f(rng), w / 2.0 + c(rng), h / 2.0 + c(rng), d);
}

TEST(Intrinsics, ValidatesParameters) {
    EXPECT_ERROR_CONTAINS(Intrinsics(0, 480, 500, 500, 320, 240), "image size must be positive");
    EXPECT_ERROR_CONTAINS(Intrinsics(640, 480, -1, 500, 320, 240), "focal lengths");
    EXPECT_ERROR_CONTAINS(Intrinsics(640, 480, 500, 0, 320, 240), "focal lengths");
    EXPECT_ERROR_CONTAINS(Intrinsics(640, 480, 500, 500, NAN, 240), "principal point");
    EXPECT_ERROR_CONTAINS(Intrinsics(640, 480, 500, 500, 320, 240, {NAN}), "finite");
}

TEST(Intrinsics, UnprojectThenProjectIsIdentity) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0, 639), v(0, 479), z(0.3, 8.0);
    for (int trial = 0; trial < 50; ++trial) {
        const Intrinsics k = RandomIntrinsics(rng, trial % 2 == 1);
        for (int i = 0; i < 50; ++i) {
            const Eigen::Vector2d px(u(rng), v(rng));
            const double depth = z(rng);
            const Eigen::Vector3d p = k.Unproject(px, depth);
            EXPECT_NEAR(p.z(), depth, 1e-12);
            EXPECT_LT((k.Project(p) - px).norm(), 1e-6) << k.ToString();
        }
    }
}

TEST(Intrinsics, NoDistortionMatchesEquation22) {
    const Intrinsics k(512, 424, 365.0, 364.0, 256.5, 203.2);
    const Eigen::Vector3d p = k.Unproject({100, 50}, 2.0);
    EXPECT_DOUBLE_EQ(p.x(), (100 - 256.5) * 2.0 / 365.0);
    EXPECT_DOUBLE_EQ(p.y(), (50 - 203.2) * 2.0 / 364.0);
}

TEST(Intrinsics, ProjectMatchesOpenCvProjectPoints) {
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> xy(-0.6, 0.6), z(0.5, 6.0);
    for (int trial = 0; trial < 20; ++trial) {
        const Intrinsics k = RandomIntrinsics(rng, true);
        cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx(), 0, k.cx(), 0, k.fy(), k.cy(), 0, 0, 1);
        cv::Mat D(1, 5, CV_64F);
        for (int i = 0; i < 5; ++i) D.at<double>(i) = k.distortion()[i];
        std::vector<cv::Point3d> pts;
        for (int i = 0; i < 30; ++i) {
            const double depth = z(rng);
            pts.emplace_back(xy(rng) * depth, xy(rng) * depth, depth);
        }
        std::vector<cv::Point2d> cv_px;
        cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, cv_px);
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const Eigen::Vector2d px = k.Project({pts[i].x, pts[i].y, pts[i].z});
            EXPECT_NEAR(px.x(), cv_px[i].x, 1e-8);
            EXPECT_NEAR(px.y(), cv_px[i].y, 1e-8);
        }
        // Undistortion agrees with OpenCV's (iterated to convergence there too).
        std::vector<cv::Point2d> und;
        cv::undistortPoints(cv_px, und, K, D, cv::noArray(), cv::noArray(),
                            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100,
                                             1e-14));
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const Eigen::Vector2d n = k.Normalize({cv_px[i].x, cv_px[i].y});
            EXPECT_NEAR(n.x(), und[i].x, 1e-7);
            EXPECT_NEAR(n.y(), und[i].y, 1e-7);
        }
    }
}

TEST(Intrinsics, ResizedKeepsRaysThroughPixelCorners) {
    const Intrinsics k(1920, 1080, 1050, 1050, 959.5, 539.5);
    const Intrinsics half = k.Resized(960, 540);
    EXPECT_DOUBLE_EQ(half.fx(), 525);
    EXPECT_DOUBLE_EQ(half.cx(), 479.5);
    const Eigen::Vector3d p(0.3, -0.2, 2.0);
    const Eigen::Vector2d a = k.Project(p), b = half.Project(p);
    EXPECT_NEAR(b.x() + 0.5, (a.x() + 0.5) / 2, 1e-9);
    EXPECT_NEAR(b.y() + 0.5, (a.y() + 0.5) / 2, 1e-9);
}

TEST(Intrinsics, ContainsUsesPixelCentres) {
    const Intrinsics k(10, 5, 10, 10, 5, 2.5);
    EXPECT_TRUE(k.Contains({-0.4, 0}));
    EXPECT_TRUE(k.Contains({9.49, 4.49}));
    EXPECT_FALSE(k.Contains({9.5, 0}));
    EXPECT_FALSE(k.Contains({0, -0.6}));
}

}  // namespace
}  // namespace percept
