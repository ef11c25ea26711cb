// Intrinsics from rendered views with a known lens, the bad cases (too few views, all
// fronto-parallel), and OpenCV's stereo photos against OpenCV's own calibrateCamera.
#include "StereoPhotos.hpp"
#include "TestSupport.hpp"

#include "percept/calib/BoardSimulation.hpp"
#include "percept/calib/IntrinsicCalibration.hpp"
#include "percept/io/ImageIo.hpp"

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace percept::test {
namespace {

using namespace percept::calib;
namespace fs = std::filesystem;

const Intrinsics kTruth(640, 480, 530, 528, 322.0, 236.5, {-0.12, 0.09, 0.0008, -0.0004, -0.02, 0, 0, 0});

// A board at `distance`, its centre at image offset (ox, oy) of the optical axis (metres at that
// distance), tilted by (ax, ay) degrees about its x and y axes.
Isometry3d View(const BoardSpec& board, double distance, double ox, double oy, double ax, double ay) {
    Isometry3d T = Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(ay * M_PI / 180, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(ax * M_PI / 180, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(ox, oy, distance) - T.linear() * Eigen::Vector3d(board.WidthM() / 2, board.HeightM() / 2, 0);
    return T;
}

std::vector<BoardDetection> RenderedViews(const BoardSpec& board, bool tilted, int count) {
    Rng rng(17);
    const BoardDetector detector(board);
    std::vector<BoardDetection> out;
    int attempts = 0;
    while (static_cast<int>(out.size()) < count && attempts++ < 20 * count) {
        const double ax = tilted ? rng.Uniform(-40, 40) : rng.Uniform(-3, 3);
        const double ay = tilted ? rng.Uniform(-40, 40) : rng.Uniform(-3, 3);
        const double z = rng.Uniform(0.55, 1.0);
        const Isometry3d T = View(board, z, rng.Uniform(-0.3, 0.3) * z, rng.Uniform(-0.22, 0.22) * z, ax, ay);
        if (!BoardVisible(board, kTruth, T)) continue;
        out.push_back(detector.Detect(RenderBoardView(board, kTruth, T, rng).View()));
    }
    return out;
}

TEST(IntrinsicCalibration, RecoversARenderedLens) {
    const BoardSpec board = ParseBoardSpec("chessboard:9x6:0.03");
    auto views = RenderedViews(board, true, 24);
    views.push_back(BoardDetection{{}, {}, "no chessboard"});  // a frame without the board
    const IntrinsicsResult r = CalibrateIntrinsics(board, 640, 480, views);
    const Intrinsics& k = r.intrinsics;
    EXPECT_LT(r.rms_px, 0.3);
    EXPECT_NEAR(k.fx(), kTruth.fx(), 0.005 * kTruth.fx());
    EXPECT_NEAR(k.fy(), kTruth.fy(), 0.005 * kTruth.fy());
    EXPECT_NEAR(k.cx(), kTruth.cx(), 2.0);
    EXPECT_NEAR(k.cy(), kTruth.cy(), 2.0);
    // The lens: where a point near the image corner lands, to a fraction of a pixel.
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.5, 0.35, 1.0), Eigen::Vector3d(-0.45, 0.3, 1.0)}) {
        EXPECT_LT((k.Project(p) - kTruth.Project(p)).norm(), 1.0);
    }
    EXPECT_GE(r.used_views, 20);
    EXPECT_EQ(r.views.back().used, false);
    EXPECT_EQ(r.views.back().why_not, "no chessboard");
    EXPECT_EQ(r.sigmas.size(), 9u);
    EXPECT_GT(r.coverage, 0.5);
    EXPECT_GT(r.max_tilt_deg, 25.0);
}

TEST(IntrinsicCalibration, RefusesTooFewAndFrontoParallelViews) {
    const BoardSpec board = ParseBoardSpec("chessboard:9x6:0.03");
    const auto tilted = RenderedViews(board, true, 3);
    EXPECT_ERROR_CONTAINS(CalibrateIntrinsics(board, 640, 480, tilted), "needs at least 4");
    const auto flat = RenderedViews(board, false, 10);
    EXPECT_ERROR_CONTAINS(CalibrateIntrinsics(board, 640, 480, flat), "nearly fronto-parallel");
}

TEST(IntrinsicCalibration, DropsAViewThatDoesNotFit) {
    const BoardSpec board = ParseBoardSpec("chessboard:9x6:0.03");
    auto views = RenderedViews(board, true, 16);
    // One view's first row of corners 6 px off: a wrong detection.
    auto& bad = views[3];
    for (int i = 0; i < 9; ++i) bad.pixels[static_cast<std::size_t>(i)].y() += 6;
    const IntrinsicsResult r = CalibrateIntrinsics(board, 640, 480, views);
    EXPECT_FALSE(r.views[3].used);
    EXPECT_NE(r.views[3].why_not.find("outlier"), std::string::npos) << r.views[3].why_not;
    EXPECT_NEAR(r.intrinsics.fx(), kTruth.fx(), 0.01 * kTruth.fx());
}

TEST(IntrinsicCalibration, OpenCvStereoPhotosAgreeWithOpenCvsCalibrateCamera) {
    PERCEPT_REQUIRE_STEREO_PHOTOS(photos, "left");
    const BoardSpec board = ParseBoardSpec("chessboard:9x6:0.025");
    const BoardDetector detector(board);
    std::vector<BoardDetection> views;
    // OpenCV's own pipeline (samples/cpp/calibration.cpp): default detection flags,
    // cornerSubPix 11x11, calibrateCamera with 5 coefficients.
    std::vector<std::vector<cv::Point2f>> cv_image;
    std::vector<std::vector<cv::Point3f>> cv_object;
    for (const auto& p : photos) {
        const auto gray = io::ReadImage8(p);
        views.push_back(detector.Detect(gray.View()));
        const cv::Mat m = cv::imread(p.string(), cv::IMREAD_GRAYSCALE);
        std::vector<cv::Point2f> corners;
        if (!cv::findChessboardCorners(m, cv::Size(9, 6), corners)) continue;
        cv::cornerSubPix(m, corners, cv::Size(11, 11), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.0001));
        cv_image.push_back(corners);
        std::vector<cv::Point3f> object;
        for (int r = 0; r < 6; ++r) for (int c = 0; c < 9; ++c) object.emplace_back(c * 0.025f, r * 0.025f, 0.f);
        cv_object.push_back(object);
    }
    cv::Mat K, dist;
    std::vector<cv::Mat> rvecs, tvecs;
    const double cv_rms = cv::calibrateCamera(cv_object, cv_image, cv::Size(640, 480), K, dist, rvecs, tvecs);

    const IntrinsicsResult r = CalibrateIntrinsics(board, 640, 480, views);
    EXPECT_EQ(r.used_views, static_cast<int>(cv_image.size()));
    // The corners, not the solve, make the difference: OpenCV's fixed 11x11 window (23x23
    // pixels) reaches past the neighbouring corners on the smallest boards (left02).
    EXPECT_LE(r.rms_px, cv_rms + 0.02) << "OpenCV " << cv_rms;
    EXPECT_NEAR(r.intrinsics.fx(), K.at<double>(0, 0), 0.01 * K.at<double>(0, 0));
    EXPECT_NEAR(r.intrinsics.fy(), K.at<double>(1, 1), 0.01 * K.at<double>(1, 1));
    EXPECT_NEAR(r.intrinsics.cx(), K.at<double>(0, 2), 3.0);
    EXPECT_NEAR(r.intrinsics.cy(), K.at<double>(1, 2), 3.0);
    std::printf("left camera: percept fx %.2f fy %.2f cx %.2f cy %.2f RMS %.3f px (%d views); "
                "OpenCV fx %.2f fy %.2f cx %.2f cy %.2f RMS %.3f px (%zu views)\n",
                r.intrinsics.fx(), r.intrinsics.fy(), r.intrinsics.cx(), r.intrinsics.cy(), r.rms_px, r.used_views,
                K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2), cv_rms, cv_image.size());
}

}  // namespace
}  // namespace percept::test
