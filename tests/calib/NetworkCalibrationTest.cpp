// Camera poses from board placements: the simulated office (4 cameras, true poses known), the
// bad cases, and OpenCV's stereo photos against OpenCV's stereo calibration sample.
#include "StereoPhotos.hpp"
#include "TestSupport.hpp"

#include "percept/calib/BoardSimulation.hpp"
#include "percept/calib/IntrinsicCalibration.hpp"
#include "percept/calib/NetworkCalibration.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/sim/Scenario.hpp"
#include "percept/sim/Simulator.hpp"

#include <fmt/format.h>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace percept::test {
namespace {

using namespace percept::calib;
namespace fs = std::filesystem;

NetworkInfo Office() {
    return sim::Simulator(sim::LoadScenario(fs::path(PERCEPT_SOURCE_DIR) / "config/scenarios/office-4cam.yaml")).network();
}

struct Rendered {
    std::vector<CameraToCalibrate> cameras;
    std::vector<BoardView> views;
    std::vector<BoardPlacement> placements;
};

Rendered Render(const NetworkInfo& network, const BoardSpec& board, int placements, std::uint64_t seed) {
    Rendered out;
    out.placements = PlaceBoards(network, board, placements, seed);
    const BoardDetector detector(board);
    Rng rng(seed);
    for (const auto& cam : network.cameras) {
        out.cameras.push_back({cam.id, BoardImager(cam)});
        const Isometry3d T_world_imager = BoardImagerPose(cam);
        for (std::size_t p = 0; p < out.placements.size(); ++p) {
            const Isometry3d T = T_world_imager.inverse() * out.placements[p].T_world_board;
            if (!BoardVisible(board, BoardImager(cam), T)) continue;
            BoardDetection d = detector.Detect(RenderBoardView(board, BoardImager(cam), T, rng).View());
            if (!d.empty()) out.views.push_back({cam.id, static_cast<std::int64_t>(p), std::move(d)});
        }
    }
    return out;
}

TEST(NetworkCalibration, RecoversTheSimulatedOfficeWithin1cmAnd03Degrees) {
    const NetworkInfo network = Office();
    const BoardSpec board = ParseBoardSpec("chessboard:8x5:0.15");
    const Rendered r = Render(network, board, 30, 7);
    const NetworkResult result = CalibrateNetwork(board, r.cameras, r.views);
    ASSERT_TRUE(result.unconnected().empty());
    EXPECT_LT(result.rms_px, 0.3);
    // The world frame from the board laid on the floor (placement 0).
    ASSERT_FALSE(result.placements.empty());
    ASSERT_EQ(result.placements.front(), 0);
    const Isometry3d T_world_ref = r.placements[0].T_world_board * FloorBoardToWorld() *
                                   (result.T_ref_board.front() * FloorBoardToWorld()).inverse();
    for (std::size_t c = 0; c < network.cameras.size(); ++c) {
        const auto& report = result.cameras[c];
        const Isometry3d estimate = T_world_ref * report.T_ref_cam;
        const Isometry3d truth = BoardImagerPose(network.cameras[c]);
        const double mm = TranslationDistance(estimate, truth) * 1000;
        const double deg = RotationDistance(estimate, truth) * 180 / M_PI;
        std::printf("%s: %.1f mm, %.3f deg from the truth; %d views, %.3f px, sigma %.1f mm %.3f deg\n",
                    report.id.c_str(), mm, deg, report.views, report.rms_px, report.sigma_position_mm,
                    report.sigma_rotation_deg);
        EXPECT_LT(mm, 10.0) << report.id;
        EXPECT_LT(deg, 0.3) << report.id;
        if (c > 0) {
            EXPECT_GT(report.sigma_position_mm, 0.0);
            EXPECT_LT(report.sigma_position_mm, 10.0);
        }
    }
}

TEST(NetworkCalibration, ChArUcoInTwoKinectV1sWithin1cmAnd03Degrees) {
    const NetworkInfo network =
        sim::Simulator(sim::LoadScenario(fs::path(PERCEPT_SOURCE_DIR) / "config/scenarios/single-person-2kinect1.yaml")).network();
    const BoardSpec board = ParseBoardSpec("charuco:5x4:0.14:0.1:DICT_4X4_50");
    const Rendered r = Render(network, board, 24, 5);
    const NetworkResult result = CalibrateNetwork(board, r.cameras, r.views);
    ASSERT_TRUE(result.unconnected().empty());
    const Isometry3d truth = BoardImagerPose(network.cameras[0]).inverse() * BoardImagerPose(network.cameras[1]);
    const Isometry3d estimate = result.cameras[1].T_ref_cam;
    std::printf("ChArUco, 2 Kinect v1: %zu views, RMS %.3f px, %.1f mm, %.3f deg from the truth\n", r.views.size(),
                result.rms_px, TranslationDistance(estimate, truth) * 1000, RotationDistance(estimate, truth) * 180 / M_PI);
    EXPECT_LT(TranslationDistance(estimate, truth), 0.01);
    EXPECT_LT(RotationDistance(estimate, truth) * 180 / M_PI, 0.3);
}

TEST(NetworkCalibration, DropsAWrongViewAndReportsAnUnconnectedCamera) {
    NetworkInfo network = Office();
    const BoardSpec board = ParseBoardSpec("chessboard:8x5:0.15");
    Rendered r = Render(network, board, 16, 11);
    // One view with its corners numbered backwards (the board's 180-degree turn misread), in
    // the placement that the most cameras see, so the others out-vote it.
    std::map<std::int64_t, int> seen_by;
    for (const auto& v : r.views) ++seen_by[v.placement];
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < r.views.size(); ++i) {
        if (seen_by[r.views[i].placement] > seen_by[r.views[wrong].placement]) wrong = i;
    }
    std::reverse(r.views[wrong].detection.pixels.begin(), r.views[wrong].detection.pixels.end());
    const std::string moved_camera = r.views[wrong].camera_id;
    const std::int64_t moved_placement = r.views[wrong].placement;
    // A camera that shares no placement with the others.
    r.cameras.push_back({"lonely", r.cameras[0].intrinsics});
    const NetworkResult result = CalibrateNetwork(board, r.cameras, r.views);
    bool dropped = false;
    std::string list;
    for (const auto& d : result.dropped) {
        dropped |= d.camera_id == moved_camera && d.placement == moved_placement;
        list += fmt::format(" {}/{} ({})", d.camera_id, d.placement, d.reason);
    }
    EXPECT_TRUE(dropped) << "wrong " << moved_camera << "/" << moved_placement << ", seen by "
                         << seen_by[moved_placement] << "; dropped:" << list;
    ASSERT_EQ(result.unconnected(), std::vector<std::string>{"lonely"});
    EXPECT_LT(result.rms_px, 0.3);
}

TEST(NetworkCalibration, RefusesPlacementsSeenByOneCameraAndUnknownCameras) {
    const NetworkInfo network = Office();
    const BoardSpec board = ParseBoardSpec("chessboard:8x5:0.15");
    Rendered r = Render(network, board, 8, 3);
    std::vector<BoardView> one;
    for (const auto& v : r.views) {
        if (v.camera_id == "cam1") one.push_back(v);
    }
    EXPECT_ERROR_CONTAINS(CalibrateNetwork(board, r.cameras, one), "no board placement is seen by two cameras");
    r.views.front().camera_id = "nope";
    EXPECT_ERROR_CONTAINS(CalibrateNetwork(board, r.cameras, r.views), "camera 'nope', which is not in the network");
    NetworkOptions options;
    options.reference = "cam9";
    EXPECT_ERROR_CONTAINS(CalibrateNetwork(board, r.cameras, {}, options), "reference camera 'cam9'");
    EXPECT_ERROR_CONTAINS(CalibrateNetwork(ParseBoardSpec("chessboard:8x6:0.09"), r.cameras, r.views),
                          "looks the same turned by 180 degrees");
}

TEST(NetworkCalibration, OpenCvStereoPhotosAgreeWithOpenCvsStereoSample) {
    PERCEPT_REQUIRE_STEREO_PHOTOS(left, "left");
    PERCEPT_REQUIRE_STEREO_PHOTOS(right, "right");
    const BoardSpec board = ParseBoardSpec("chessboard:9x6:0.025");
    const BoardDetector detector(board);
    std::vector<BoardDetection> dl, dr;
    std::vector<BoardView> views;
    // OpenCV's samples/cpp/stereo_calib.cpp: pairs where both sides find the board,
    // cornerSubPix 11x11, initCameraMatrix2D, then stereoCalibrate with its flags.
    std::vector<std::vector<cv::Point2f>> cv_left, cv_right;
    std::vector<std::vector<cv::Point3f>> cv_object;
    for (std::size_t i = 0; i < left.size(); ++i) {
        dl.push_back(detector.Detect(io::ReadImage8(left[i]).View()));
        dr.push_back(detector.Detect(io::ReadImage8(right[i]).View()));
        views.push_back({"left", static_cast<std::int64_t>(i), dl.back()});
        views.push_back({"right", static_cast<std::int64_t>(i), dr.back()});
        std::vector<cv::Point2f> cl, cr;
        const cv::Mat ml = cv::imread(left[i].string(), cv::IMREAD_GRAYSCALE), mr = cv::imread(right[i].string(), cv::IMREAD_GRAYSCALE);
        const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
        if (!cv::findChessboardCorners(ml, cv::Size(9, 6), cl, flags) || !cv::findChessboardCorners(mr, cv::Size(9, 6), cr, flags)) continue;
        const cv::TermCriteria term(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01);
        cv::cornerSubPix(ml, cl, cv::Size(11, 11), cv::Size(-1, -1), term);
        cv::cornerSubPix(mr, cr, cv::Size(11, 11), cv::Size(-1, -1), term);
        cv_left.push_back(cl);
        cv_right.push_back(cr);
        std::vector<cv::Point3f> object;
        for (int r = 0; r < 6; ++r) for (int c = 0; c < 9; ++c) object.emplace_back(c * 0.025f, r * 0.025f, 0.f);
        cv_object.push_back(object);
    }
    const cv::Size size(640, 480);
    cv::Mat K1 = cv::initCameraMatrix2D(cv_object, cv_left, size, 0), K2 = cv::initCameraMatrix2D(cv_object, cv_right, size, 0);
    cv::Mat D1, D2, R, T, E, F;
    const double cv_rms = cv::stereoCalibrate(
        cv_object, cv_left, cv_right, K1, D1, K2, D2, size, R, T, E, F,
        cv::CALIB_FIX_ASPECT_RATIO + cv::CALIB_ZERO_TANGENT_DIST + cv::CALIB_USE_INTRINSIC_GUESS + cv::CALIB_SAME_FOCAL_LENGTH +
            cv::CALIB_RATIONAL_MODEL + cv::CALIB_FIX_K3 + cv::CALIB_FIX_K4 + cv::CALIB_FIX_K5,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-5));
    // OpenCV: x_right = R x_left + T, so the left camera in the right's frame; percept gives
    // T_left_right (the right camera in the left's frame).
    Eigen::Matrix3d cv_R;
    for (int a = 0; a < 3; ++a) for (int b = 0; b < 3; ++b) cv_R(a, b) = R.at<double>(a, b);
    const Eigen::Vector3d cv_T(T.at<double>(0), T.at<double>(1), T.at<double>(2));
    Isometry3d cv_right_left = Isometry3d::Identity();
    cv_right_left.linear() = cv_R;
    cv_right_left.translation() = cv_T;

    const auto il = CalibrateIntrinsics(board, 640, 480, dl), ir = CalibrateIntrinsics(board, 640, 480, dr);
    const NetworkResult result = CalibrateNetwork(board, {{"left", il.intrinsics}, {"right", ir.intrinsics}}, views);
    ASSERT_TRUE(result.unconnected().empty());
    const Isometry3d ours = result.cameras[1].T_ref_cam;  // T_left_right

    // OpenCV's stereoCalibrate on the same corners: with percept's intrinsics held (the same
    // problem: must agree closely), and refining them jointly with the full plumb-bob model.
    auto to_cv = [](const Intrinsics& k, cv::Mat& K, cv::Mat& D) {
        K = (cv::Mat_<double>(3, 3) << k.fx(), 0, k.cx(), 0, k.fy(), k.cy(), 0, 0, 1);
        D = cv::Mat(1, 5, CV_64F);
        for (int i = 0; i < 5; ++i) D.at<double>(i) = k.distortion()[static_cast<std::size_t>(i)];
    };
    auto stereo = [&](int flags) {
        std::vector<std::vector<cv::Point2f>> pl, pr;
        std::vector<std::vector<cv::Point3f>> po;
        for (std::size_t i = 0; i < dl.size(); ++i) {
            if (dl[i].size() != 54 || dr[i].size() != 54) continue;
            std::vector<cv::Point2f> a, b;
            std::vector<cv::Point3f> o;
            for (int id = 0; id < 54; ++id) {
                a.emplace_back(static_cast<float>(dl[i].pixels[static_cast<std::size_t>(id)].x()), static_cast<float>(dl[i].pixels[static_cast<std::size_t>(id)].y()));
                b.emplace_back(static_cast<float>(dr[i].pixels[static_cast<std::size_t>(id)].x()), static_cast<float>(dr[i].pixels[static_cast<std::size_t>(id)].y()));
                const Eigen::Vector3d c = board.Corner(id);
                o.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()), 0.f);
            }
            pl.push_back(a);
            pr.push_back(b);
            po.push_back(o);
        }
        cv::Mat Ka, Da, Kb, Db, Rm, Tm, Em, Fm;
        to_cv(il.intrinsics, Ka, Da);
        to_cv(ir.intrinsics, Kb, Db);
        cv::stereoCalibrate(po, pl, pr, Ka, Da, Kb, Db, size, Rm, Tm, Em, Fm, flags,
                            cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-7));
        Isometry3d right_left = Isometry3d::Identity();
        for (int a = 0; a < 3; ++a) {
            for (int b = 0; b < 3; ++b) right_left.linear()(a, b) = Rm.at<double>(a, b);
            right_left.translation()(a) = Tm.at<double>(a);
        }
        return Isometry3d(right_left.inverse());
    };
    const Isometry3d held = stereo(cv::CALIB_FIX_INTRINSIC), joint = stereo(cv::CALIB_USE_INTRINSIC_GUESS);
    EXPECT_LT(TranslationDistance(ours, held), 0.0002);  // 0.2 mm of an 83 mm baseline
    EXPECT_LT(RotationDistance(ours, held) * 180 / M_PI, 0.02);
    EXPECT_LT(TranslationDistance(ours, joint), 0.001);
    EXPECT_LT(RotationDistance(ours, joint) * 180 / M_PI, 0.1);

    // OpenCV's stereo sample as it runs (its own corners, one focal length for both cameras,
    // no tangential distortion, k3 fixed): the same baseline; its rotation differs by about a
    // degree, which its restricted lens model explains (RMS 0.63 px against percept's 0.25).
    // The bounds are a regression alarm set on these photos.
    const Isometry3d theirs = cv_right_left.inverse();
    const double baseline = ours.translation().norm(), cv_baseline = theirs.translation().norm();
    const double rot_diff = RotationDistance(ours, theirs) * 180 / M_PI;
    std::printf("stereo: percept baseline %.2f mm, rotation %.3f deg, RMS %.3f px (%zu placements); "
                "stereoCalibrate with percept's intrinsics held: %.2f mm, %.3f deg; refined jointly: %.2f mm, "
                "%.3f deg; OpenCV's sample: %.2f mm, %.3f deg, RMS %.3f px (%zu pairs), %.3f deg from percept's\n",
                baseline * 1000, Eigen::AngleAxisd(ours.linear()).angle() * 180 / M_PI, result.rms_px,
                result.placements.size(), held.translation().norm() * 1000,
                Eigen::AngleAxisd(held.linear()).angle() * 180 / M_PI, joint.translation().norm() * 1000,
                Eigen::AngleAxisd(joint.linear()).angle() * 180 / M_PI, cv_baseline * 1000,
                Eigen::AngleAxisd(theirs.linear()).angle() * 180 / M_PI, cv_rms, cv_left.size(), rot_diff);
    EXPECT_NEAR(baseline, cv_baseline, 0.01 * cv_baseline);
    EXPECT_LT(rot_diff, 1.5);
    EXPECT_LT(result.rms_px, 0.5);
}

}  // namespace
}  // namespace percept::test
