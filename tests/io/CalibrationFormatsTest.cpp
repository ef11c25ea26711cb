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

// OpenCV FileStorage files as cv::FileStorage writes them: YAML with !!opencv-matrix, and XML.
// The same camera (rotated 30 degrees about x, t in millimetres) once with R, once with rvec.
constexpr const char* kOpenCvYaml = R"(%YAML:1.0
---
camera_id: "left"
image_width: 1280
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1000., 0., 640., 0., 1001., 360., 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.1, 0.01, 0.001, -0.002, 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 0.8660254037844387, -0.5, 0., 0.5, 0.8660254037844387 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 100., -200., 3000. ]
)";
constexpr const char* kOpenCvXml = R"(<?xml version="1.0"?>
<opencv_storage>
<image_size>1280 720</image_size>
<camera_matrix type_id="opencv-matrix"><rows>3</rows><cols>3</cols><dt>d</dt>
  <data>1000. 0. 640. 0. 1001. 360. 0. 0. 1.</data></camera_matrix>
<dist_coeffs type_id="opencv-matrix"><rows>5</rows><cols>1</cols><dt>d</dt>
  <data>-0.1 0.01 0.001 -0.002 0.</data></dist_coeffs>
<rvec type_id="opencv-matrix"><rows>3</rows><cols>1</cols><dt>d</dt>
  <data>0.5235987755982988 0. 0.</data></rvec>
<tvec>100. -200. 3000.</tvec>
</opencv_storage>
)";

TEST(CalibrationFormats, OpenCvYamlAndXmlProjectAsOpenCvWould) {
    TempDir dir;
    WriteText(dir / "left.yaml", kOpenCvYaml);
    WriteText(dir / "right.xml", kOpenCvXml);
    const NetworkInfo net = io::ReadOpenCvCalibration({dir / "left.yaml", dir / "right.xml"}, 0.001);
    ASSERT_EQ(net.cameras.size(), 2u);
    EXPECT_EQ(net.cameras[0].id, "left");   // camera_id
    EXPECT_EQ(net.cameras[1].id, "right");  // the file's stem
    // X_cam = R X + t (t in mm -> m), then OpenCV's pinhole with k1 k2 p1 p2 k3, written out.
    Eigen::Matrix3d R;
    R << 1, 0, 0, 0, 0.8660254037844387, -0.5, 0, 0.5, 0.8660254037844387;
    const Eigen::Vector3d X(0.3, 0.2, 1.5), x = R * X + Eigen::Vector3d(0.1, -0.2, 3.0);
    const double a = x.x() / x.z(), b = x.y() / x.z(), r2 = a * a + b * b;
    const double radial = 1 - 0.1 * r2 + 0.01 * r2 * r2;
    const double ad = a * radial + 2 * 0.001 * a * b + -0.002 * (r2 + 2 * a * a);
    const double bd = b * radial + 0.001 * (r2 + 2 * b * b) + 2 * -0.002 * a * b;
    const Eigen::Vector2d expected(1000 * ad + 640, 1001 * bd + 360);
    for (const CameraInfo& c : net.cameras) {
        EXPECT_EQ(c.color->width(), 1280);
        EXPECT_FALSE(c.has_depth);
        EXPECT_LT((c.color->Project(c.T_world_cam.inverse() * X) - expected).norm(), 1e-6) << c.id;
    }
}

TEST(CalibrationFormats, BrokenOpenCvFilesNameTheFileAndField) {
    TempDir dir;
    WriteText(dir / "a.yaml", "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n");
    EXPECT_ERROR_CONTAINS(io::ReadOpenCvCalibration({dir / "a.yaml"}), "a.yaml: camera a: no camera_matrix");
    WriteText(dir / "b.yaml", std::string(kOpenCvYaml).substr(0, 200));  // truncated
    EXPECT_ERROR_CONTAINS(io::ReadOpenCvCalibration({dir / "b.yaml"}), "b.yaml");
    WriteText(dir / "c.yaml", "this is not a calibration [");
    EXPECT_ERROR_CONTAINS(io::ReadOpenCvCalibration({dir / "c.yaml"}), "c.yaml");
    std::string no_pose(kOpenCvYaml);
    no_pose = no_pose.substr(0, no_pose.find("R: !!"));
    WriteText(dir / "d.yaml", no_pose);
    EXPECT_ERROR_CONTAINS(io::ReadOpenCvCalibration({dir / "d.yaml"}), "no pose (R or rvec");
    std::string skewed(kOpenCvYaml);
    skewed.replace(skewed.find("1000., 0., 640."), 15, "1000., 3., 640.");
    WriteText(dir / "e.yaml", skewed);
    EXPECT_ERROR_CONTAINS(io::ReadOpenCvCalibration({dir / "e.yaml"}), "skewed");
    WriteText(dir / "left.yaml", kOpenCvYaml);
    EXPECT_ERROR_CONTAINS(io::ReadOpenCvCalibration({dir / "left.yaml", dir / "left.yaml"}), "used twice");
    EXPECT_ERROR_CONTAINS(io::ReadOpenCvCalibration({dir / "left.yaml"}, -1.0), "unit must be positive");
    EXPECT_ERROR_CONTAINS(io::ReadOpenCvCalibration({dir / "none.yaml"}), "no such calibration file");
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
