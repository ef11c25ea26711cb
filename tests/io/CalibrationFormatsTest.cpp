// Other tools' multi-camera calibrations: exact hand-made files (a point must project to the
// same pixel before and after conversion), broken ones, and the real Shelf file.
#include "TestSupport.hpp"

#include "percept/io/Calibration.hpp"
#include "percept/io/CalibrationFormats.hpp"

#include <Eigen/Geometry>

namespace percept::test {
namespace {

// A Panoptic-style camera: rotated 30 degrees about y, t in centimetres, the world's y down.
constexpr const char* kPanoptic = R"({"calibDataSource": "hand-made", "cameras": [
  {"name": "00_03", "type": "hd", "resolution": [1920, 1080],
   "K": [[1400, 0, 950], [0, 1395, 545], [0, 0, 1]], "distCoef": [0, 0, 0, 0, 0],
   "R": [[0.8660254037844387, 0, -0.5], [0, 1, 0], [0.5, 0, 0.8660254037844387]],
   "t": [[20], [-100], [300]]},
  {"name": "01_01", "type": "vga", "resolution": [640, 480],
   "K": [[745, 0, 320], [0, 745, 240], [0, 0, 1]], "distCoef": [-0.3, 0.1, 0, 0, 0],
   "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [[0], [0], [400]]}]})";

TEST(CalibrationFormats, PanopticIsTurnedToZUpAndMetresAndProjectsTheSame) {
    TempDir dir;
    WriteText(dir / "calibration_seq.json", kPanoptic);
    const NetworkInfo net = io::ReadPanopticCalibration(dir / "calibration_seq.json");
    ASSERT_EQ(net.cameras.size(), 2u);
    const CameraInfo& hd = net.cameras[0];
    EXPECT_EQ(hd.id, "00_03");
    EXPECT_FALSE(hd.has_depth);
    EXPECT_EQ(hd.color->width(), 1920);
    EXPECT_EQ(net.cameras[1].color->distortion()[0], -0.3);
    // A point of Panoptic's world (cm, y down) and the same point in percept's (m, z up).
    const Eigen::Vector3d q_pan(10, -50, 200), q(0.10, 2.00, 0.50);
    Eigen::Matrix3d R;
    R << 0.8660254037844387, 0, -0.5, 0, 1, 0, 0.5, 0, 0.8660254037844387;
    const Eigen::Vector3d x_cam = R * q_pan + Eigen::Vector3d(20, -100, 300);
    const Eigen::Vector2d expected(1400 * x_cam.x() / x_cam.z() + 950, 1395 * x_cam.y() / x_cam.z() + 545);
    const Eigen::Vector2d got = hd.color->Project(hd.T_world_cam.inverse() * q);
    EXPECT_LT((got - expected).norm(), 1e-9);
    // Height: minus the camera centre's y in Panoptic (y down), in metres (C = -Rᵀ t).
    const Eigen::Vector3d c_pan = -R.transpose() * Eigen::Vector3d(20, -100, 300);
    EXPECT_NEAR(hd.T_world_cam.translation().z(), -c_pan.y() / 100, 1e-12);
    // Only the types asked for; round trip through network.yaml.
    EXPECT_EQ(io::ReadPanopticCalibration(dir / "calibration_seq.json", {"vga"}).cameras.size(), 1u);
    io::WriteNetworkYaml(dir / "network.yaml", net);
    const NetworkInfo back = io::ReadNetworkYaml(dir / "network.yaml");
    EXPECT_LT((back.cameras[0].color->Project(back.cameras[0].T_world_cam.inverse() * q) - expected).norm(), 1e-6);
}

TEST(CalibrationFormats, BrokenFilesNameTheCameraAndField) {
    TempDir dir;
    WriteText(dir / "a.json", R"({"cameras": [{"name": "x", "resolution": [10, 10], "K": [[1, 0, 0]], "R": [], "t": []}]})");
    EXPECT_ERROR_CONTAINS(io::ReadPanopticCalibration(dir / "a.json"), "camera x: K must be 3x3");
    WriteText(dir / "b.json", R"({"cameras": [{"name": "y", "resolution": [10, 10], "K": [[9, 0, 5], [0, 9, 5], [0, 0, 1]],
        "R": [[2, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [[0], [0], [1]]}]})");
    EXPECT_ERROR_CONTAINS(io::ReadPanopticCalibration(dir / "b.json"), "camera y: R is not a rotation");
    EXPECT_ERROR_CONTAINS(io::ReadPanopticCalibration(dir / "b.json", {"hd"}), "no cameras of the types");
    WriteText(dir / "c.json", "{\"0\": {\"K\": [1, 0, 0]}}");
    EXPECT_ERROR_CONTAINS(io::ReadShelfCalibration(dir / "c.json"), "c.json");
    WriteText(dir / "d.json", "[1, 2");
    EXPECT_ERROR_CONTAINS(io::ReadShelfCalibration(dir / "d.json"), "not valid JSON");
    EXPECT_ERROR_CONTAINS(io::ReadShelfCalibration(dir / "none.json"), "no such calibration file");
}

TEST(CalibrationFormats, RealShelfCalibrationHasFiveCamerasAroundTheShelf) {
    PERCEPT_REQUIRE_DATA(dir, "shelf_4dassoc");
    const NetworkInfo net = io::ReadShelfCalibration(dir / "calibration.json");
    ASSERT_EQ(net.cameras.size(), 5u);
    for (const CameraInfo& c : net.cameras) {
        EXPECT_EQ(c.color->width(), 1032);
        EXPECT_GT(c.T_world_cam.translation().z(), 0.5);   // above the floor
        EXPECT_LT(c.T_world_cam.translation().z(), 4.0);
    }
}

}  // namespace
}  // namespace percept::test
