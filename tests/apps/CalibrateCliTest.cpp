// percept calibrate as a user runs it: a simulated board recording in, a network.yaml out that
// matches the true poses; the bad cases end in one clear line and write nothing.
#include "RunPercept.hpp"
#include "TestSupport.hpp"

#include "percept/core/Random.hpp"
#include "percept/io/Calibration.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>

namespace percept {
namespace {

using Result = test::CommandResult;

Result Percept(const test::TempDir& dir, const std::string& args) { return test::RunPercept(args, dir.path()); }

// Every camera's pose relative to the first camera's, against the truth's.
void ExpectRelativePosesWithin(const NetworkInfo& truth, const NetworkInfo& ours, double metres, double degrees) {
    ASSERT_EQ(ours.cameras.size(), truth.cameras.size());
    for (std::size_t c = 1; c < truth.cameras.size(); ++c) {
        const Isometry3d a = truth.cameras[0].T_world_cam.inverse() * truth.cameras[c].T_world_cam;
        const Isometry3d b = ours.cameras[0].T_world_cam.inverse() * ours.cameras[c].T_world_cam;
        EXPECT_LT(TranslationDistance(a, b), metres) << truth.cameras[c].id;
        EXPECT_LT(RotationDistance(a, b) * 180 / M_PI, degrees) << truth.cameras[c].id;
    }
}

TEST(CalibrateCli, SimulatedOfficeComesBackWithin1cmAnd03Degrees) {
    test::TempDir dir;
    Result r = Percept(dir, "calibrate simulate --out rec --placements 30 --seed 7");
    ASSERT_EQ(r.code, 0) << r.err;
    r = Percept(dir, "calibrate network --recording rec --board chessboard:8x5:0.15 --floor-at 0 --out net.yaml "
                 "--compare-to rec/network.yaml --report-dir report --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("board size against depth"), std::string::npos) << r.out;
    const NetworkInfo truth = io::ReadNetworkYaml(dir / "rec/network.yaml");
    const NetworkInfo ours = io::ReadNetworkYaml(dir / "net.yaml");
    ExpectRelativePosesWithin(truth, ours, 0.01, 0.3);
    for (std::size_t c = 0; c < truth.cameras.size(); ++c) {
        // The floor board sets z = 0: the cameras' heights come back.
        EXPECT_NEAR(ours.cameras[c].T_world_cam.translation().z(), truth.cameras[c].T_world_cam.translation().z(), 0.01);
    }
    // x along the board's rows instead: the same cameras turned by 90 degrees about z.
    r = Percept(dir, "calibrate network --recording rec --board chessboard:8x5:0.15 --floor-at 0 --floor-x rows "
                     "--out rows.yaml --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    const NetworkInfo rows = io::ReadNetworkYaml(dir / "rows.yaml");
    for (std::size_t c = 0; c < truth.cameras.size(); ++c) {
        const Eigen::Vector3d a = ours.cameras[c].T_world_cam.translation(), b = rows.cameras[c].T_world_cam.translation();
        EXPECT_NEAR(b.x(), -a.y(), 1e-6);
        EXPECT_NEAR(b.y(), a.x(), 1e-6);
        EXPECT_NEAR(b.z(), a.z(), 1e-6);
    }
    // The world from the floor the depth sees instead: the same heights.
    r = Percept(dir, "calibrate network --recording rec --board chessboard:8x5:0.15 --floor-from-depth --out depth.yaml --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("floor 0.0"), std::string::npos) << r.out;
    const NetworkInfo from_depth = io::ReadNetworkYaml(dir / "depth.yaml");
    for (std::size_t c = 0; c < truth.cameras.size(); ++c) {
        EXPECT_NEAR(from_depth.cameras[c].T_world_cam.translation().z(), truth.cameras[c].T_world_cam.translation().z(), 0.01);
    }
    r = Percept(dir, "calibrate network --recording rec --board chessboard:8x5:0.15 --floor-from-depth --floor-at 0 --out x.yaml --quiet");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("exclude each other"), std::string::npos) << r.err;
    EXPECT_TRUE(std::filesystem::exists(dir / "report/top-view.png"));
    EXPECT_TRUE(std::filesystem::exists(dir / "report/report.json"));

    // A second run does not replace net.yaml without --overwrite.
    const std::string before = test::ReadText(dir / "net.yaml");
    r = Percept(dir, "calibrate network --recording rec --board chessboard:8x5:0.15 --out net.yaml --quiet");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("pass --overwrite"), std::string::npos) << r.err;
    EXPECT_EQ(test::ReadText(dir / "net.yaml"), before);

    // A wrong square size: depth says the board is 25% larger.
    r = Percept(dir, "calibrate network --recording rec --board chessboard:8x5:0.12 --out small.yaml --quiet");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("25% larger"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("150.0 mm, not 120.0 mm"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "small.yaml"));

    // The wrong kind of board: nothing found anywhere.
    r = Percept(dir, "calibrate network --recording rec --board charuco:5x7:0.04:0.03 --out none.yaml --quiet");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("never saw the board"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no board placement is seen by two cameras"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "none.yaml"));
}

// The board in the IR images (an RGB-D sensor calibrated on its depth camera directly).
TEST(CalibrateCli, NetworkFromIrImages) {
    test::TempDir dir;
    Result r = Percept(dir, "calibrate simulate --out rec --placements 24 --seed 3 --stream ir");
    ASSERT_EQ(r.code, 0) << r.err;
    r = Percept(dir, "calibrate network --recording rec --board chessboard:8x5:0.15 --stream ir --floor-from-depth "
                     "--out net.yaml --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    ExpectRelativePosesWithin(io::ReadNetworkYaml(dir / "rec/network.yaml"), io::ReadNetworkYaml(dir / "net.yaml"), 0.01, 0.3);
    r = Percept(dir, "calibrate network --recording rec --board chessboard:8x5:0.15 --stream color --out c.yaml --quiet");
    EXPECT_EQ(r.code, 1);  // the recording holds IR images only
    EXPECT_FALSE(std::filesystem::exists(dir / "c.yaml"));
}

TEST(CalibrateCli, IntrinsicsFromASimulatedSweep) {
    test::TempDir dir;
    Result r = Percept(dir, "calibrate simulate --sweep cam1 --placements 25 --board chessboard:9x6:0.04 --out sweep");
    ASSERT_EQ(r.code, 0) << r.err;
    r = Percept(dir, "calibrate intrinsics --recording sweep --camera cam1 --board chessboard:9x6:0.04 --out k.yaml "
                     "--report-dir report --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    const NetworkInfo truth = io::ReadNetworkYaml(dir / "sweep/network.yaml");
    const NetworkInfo ours = io::ReadNetworkYaml(dir / "k.yaml");
    const Intrinsics& a = *truth.Find("cam1")->color;
    const Intrinsics& b = *ours.Find("cam1")->color;
    EXPECT_NEAR(b.fx(), a.fx(), 0.005 * a.fx());
    EXPECT_NEAR(b.fy(), a.fy(), 0.005 * a.fy());
    EXPECT_NEAR(b.cx(), a.cx(), 2.0);
    EXPECT_NEAR(b.cy(), a.cy(), 2.0);
    // The other cameras and cam1's depth intrinsics are untouched.
    EXPECT_EQ(*ours.Find("cam1")->depth, *truth.Find("cam1")->depth);
    EXPECT_EQ(*ours.Find("cam0")->color, *truth.Find("cam0")->color);
    EXPECT_TRUE(std::filesystem::exists(dir / "report/cam1-coverage.png"));
    r = Percept(dir, "calibrate intrinsics --recording sweep --camera cam7 --board chessboard:9x6:0.04 --out k2.yaml");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("has no camera 'cam7'"), std::string::npos) << r.err;
}

// OpenCV's stereo photos as image folders: the numbers of docs/calibration.md through the
// command (the bounds are a regression alarm set on these photos).
TEST(CalibrateCli, StereoFromOpenCvsPhotos) {
    const std::filesystem::path photos = std::filesystem::path(PERCEPT_SOURCE_DIR) / "models/opencv-doc";
    if (!std::filesystem::exists(photos / "left01.jpg")) {
        GTEST_SKIP() << "OpenCV's stereo photos not found in models/opencv-doc: run scripts/fetch-calib-images.sh";
    }
    test::TempDir dir;
    const std::string images = " --images left=" + (photos / "left*.jpg").string() + " --images right=" +
                               (photos / "right*.jpg").string() + " ";
    Result r = Percept(dir, "calibrate network" + images + "--board chessboard:9x6:0.025 --out stereo.yaml");
    ASSERT_EQ(r.code, 0) << r.err;
    const NetworkInfo n = io::ReadNetworkYaml(dir / "stereo.yaml");
    ASSERT_EQ(n.cameras.size(), 2u);
    const Isometry3d T = n.cameras[0].T_world_cam.inverse() * n.cameras[1].T_world_cam;
    EXPECT_NEAR(T.translation().norm() * 1000, 83.32, 0.5);
    EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle() * 180 / M_PI, 0.436, 0.05);
    EXPECT_NEAR(n.cameras[0].color->fx(), 533.38, 1.0);
    EXPECT_FALSE(n.cameras[0].has_depth);
    // Both sources, or a pattern that matches nothing: one clear line.
    r = Percept(dir, "calibrate network --recording x" + images + "--board chessboard:9x6:0.025 --out a.yaml");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("not both"), std::string::npos) << r.err;
    r = Percept(dir, "calibrate network --images left=nowhere/*.jpg --images right=nowhere/*.png --board chessboard:9x6:0.025 --out a.yaml");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("cannot list"), std::string::npos) << r.err;
    r = Percept(dir, "calibrate network --images left=" + (photos / "*.png").string() + " --images right=" +
                         (photos / "right*.jpg").string() + " --board chessboard:9x6:0.025 --out a.yaml");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("no file matches"), std::string::npos) << r.err;
}

TEST(CalibrateCli, BoardIsWrittenAndBadSpecsAreRefused) {
    test::TempDir dir;
    Result r = Percept(dir, "calibrate board --board charuco:5x7:0.04:0.03 --out board.pdf");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("it must be 40.0 mm"), std::string::npos) << r.out;
    EXPECT_EQ(test::ReadText(dir / "board.pdf").rfind("%PDF", 0), 0u);
    r = Percept(dir, "calibrate board --board chessboard:9x6 --out b.png");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("expected chessboard:COLSxROWS:SQUARE_M"), std::string::npos) << r.err;
    r = Percept(dir, "calibrate board --board charuco:5x7:0.04:0.03 --out board.pdf");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("pass --overwrite"), std::string::npos) << r.err;
    r = Percept(dir, "calibrate intrinsics --recording nowhere --camera cam0 --board chessboard:9x6:0.025 --out k.yaml");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err.rfind("percept: ", 0), 0u) << r.err;
}

}  // namespace
}  // namespace percept

namespace percept {
namespace {

// One person walking through the simulated office; the calibration perturbed by 5 cm and 2
// degrees per camera (the reference camera only in tilt and height: the plane's origin is its).
TEST(CalibrateCli, RefineFromAWalkingPersonUndoes5cmAnd2Degrees) {
    test::TempDir dir;
    Result r = Percept(dir, std::string("sim --scenario ") + PERCEPT_SOURCE_DIR +
                                "/config/scenarios/calib-walk-4cam.yaml --out walk --no-labels --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    const NetworkInfo truth = io::ReadNetworkYaml(dir / "walk/network.yaml");
    NetworkInfo perturbed = truth;
    Rng rng(41);
    for (std::size_t c = 0; c < perturbed.cameras.size(); ++c) {
        auto& T = perturbed.cameras[c].T_world_cam;
        const Eigen::Vector3d axis = Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), c == 0 ? 0.0 : rng.Uniform(-1, 1)).normalized();
        const Eigen::Vector3d shift = c == 0 ? Eigen::Vector3d(0, 0, 0.05)
                                             : Eigen::Vector3d(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1)).normalized() * 0.05;
        T.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180, axis).toRotationMatrix() * T.linear();
        T.translation() += shift;
    }
    io::WriteNetworkYaml(dir / "perturbed.yaml", perturbed);
    r = Percept(dir, "calibrate refine --recording walk --network perturbed.yaml --out refined.yaml --step 2 --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    std::printf("%s", r.out.c_str());
    const NetworkInfo refined = io::ReadNetworkYaml(dir / "refined.yaml");
    for (std::size_t c = 0; c < truth.cameras.size(); ++c) {
        const auto& a = truth.cameras[c].T_world_cam;
        const auto& before = perturbed.cameras[c].T_world_cam;
        const auto& after = refined.cameras[c].T_world_cam;
        std::printf("%s: %.1f mm %.2f deg before, %.1f mm %.2f deg after\n", truth.cameras[c].id.c_str(),
                    TranslationDistance(a, before) * 1000, RotationDistance(a, before) * 180 / M_PI,
                    TranslationDistance(a, after) * 1000, RotationDistance(a, after) * 180 / M_PI);
        EXPECT_LT(TranslationDistance(a, after), 0.02) << truth.cameras[c].id;
        EXPECT_LT(RotationDistance(a, after) * 180 / M_PI, 0.5) << truth.cameras[c].id;
    }
    // A recording of boards, no person (at most a board taken for one by one camera): nothing
    // to refine from, a clear message, nothing written.
    r = Percept(dir, "calibrate simulate --out boards --placements 3");
    ASSERT_EQ(r.code, 0) << r.err;
    r = Percept(dir, "calibrate refine --recording boards --out none.yaml --quiet");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("refinement needs two or more"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "none.yaml"));
}

}  // namespace
}  // namespace percept
