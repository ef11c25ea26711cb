#include "percept/io/Calibration.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

namespace percept::io {
namespace {

const char* kGood = R"(format: percept-network
version: 1
name: lab
cameras:
  - id: cam0
    sensor: kinect2
    rate_hz: 30
    streams: [depth, color, ir]
    depth_intrinsics: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5,
                       distortion: [0.09, -0.27, 0, 0, 0.09]}
    color_intrinsics: {width: 960, height: 540, fx: 530, fy: 530, cx: 479.5, cy: 269.5}
    T_cam_color: {translation: [0.052, 0, 0], quaternion_xyzw: [0, 0, 0, 1]}
    T_world_cam: {translation: [1, 2, 2.5], quaternion_xyzw: [0.7071068, 0, 0, 0.7071068]}
  - id: robot_head
    sensor: kinect2
    streams: [depth]
    depth_unit_m: 0.001
    depth_intrinsics: {width: 512, height: 424, fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5}
    mount: robot
    T_base_cam: {matrix: [0, 0, 1, 0.2,  -1, 0, 0, 0,  0, -1, 0, 1.1,  0, 0, 0, 1]}
)";

TEST(NetworkYaml, ParsesEveryField) {
    const NetworkInfo net = ParseNetworkYaml(kGood, "good.yaml");
    ASSERT_EQ(net.cameras.size(), 2u);
    const CameraInfo& c = net.cameras[0];
    EXPECT_EQ(c.id, "cam0");
    EXPECT_TRUE(c.has_depth && c.has_color && c.has_ir);
    EXPECT_DOUBLE_EQ(c.depth->fx(), 365.5);
    EXPECT_DOUBLE_EQ(c.depth->distortion()[1], -0.27);
    EXPECT_EQ(c.color->width(), 960);
    EXPECT_NEAR(c.T_cam_color.translation().x(), 0.052, 1e-12);
    EXPECT_NEAR((c.T_world_cam * Eigen::Vector3d(0, 1, 0)).z(), 2.5 + 1.0, 1e-6);
    const CameraInfo& r = net.cameras[1];
    EXPECT_EQ(r.mount, Mount::kRobot);
    EXPECT_FALSE(r.has_color);
    // The camera's optical axis (z) points along the robot's x.
    EXPECT_LT((r.T_world_cam.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-9);
}

TEST(NetworkYaml, RoundTripsThroughText) {
    const NetworkInfo a = ParseNetworkYaml(kGood, "good.yaml");
    const NetworkInfo b = ParseNetworkYaml(NetworkToYaml(a), "again.yaml");
    ASSERT_EQ(a.cameras.size(), b.cameras.size());
    for (std::size_t i = 0; i < a.cameras.size(); ++i) {
        EXPECT_EQ(a.cameras[i].id, b.cameras[i].id);
        EXPECT_EQ(*a.cameras[i].depth, *b.cameras[i].depth);
        EXPECT_EQ(a.cameras[i].color, b.cameras[i].color);
        EXPECT_TRUE(a.cameras[i].T_world_cam.isApprox(b.cameras[i].T_world_cam, 1e-12));
        EXPECT_TRUE(a.cameras[i].T_cam_color.isApprox(b.cameras[i].T_cam_color, 1e-12));
        EXPECT_EQ(a.cameras[i].mount, b.cameras[i].mount);
        EXPECT_EQ(a.cameras[i].has_ir, b.cameras[i].has_ir);
    }
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return text.replace(pos, from.size(), to);
}

TEST(NetworkYaml, BadInputNamesTheLineAndField) {
    // Malformed YAML: the parser's line.
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml("format: [unclosed\n", "bad.yaml"), "bad.yaml:2");
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml("", "empty.yaml"), "empty.yaml: the file is empty");
    // Unknown key, with its line.
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "    rate_hz: 30", "    rate: 30"), "f.yaml"),
                          "f.yaml:7: unknown key 'rate' in cameras[0]");
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "name: lab", "nmae: lab"), "f.yaml"),
                          "unknown key 'nmae' in the document");
    // Wrong type.
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "fx: 365.5, fy: 365.5, cx: 255.5, cy: 211.5,\n", "fx: abc, fy: 365.5, cx: 255.5, cy: 211.5,\n"), "f.yaml"),
                          "cameras[0].depth_intrinsics.fx: expected a number, got 'abc'");
    // Missing field.
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "    streams: [depth, color, ir]\n", ""), "f.yaml"),
                          "missing required key 'cameras[0].streams'");
    // Invalid values.
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "quaternion_xyzw: [0.7071068, 0, 0, 0.7071068]", "quaternion_xyzw: [1, 1, 0, 0]"), "f.yaml"),
                          "must be a unit quaternion");
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "width: 960", "width: -960"), "f.yaml"),
                          "image size must be positive");
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "streams: [depth]", "streams: [depth, sonar]"), "f.yaml"),
                          "unknown stream 'sonar'");
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "id: robot_head", "id: cam0"), "f.yaml"),
                          "camera id 'cam0' appears twice");
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "mount: robot", "mount: ceiling"), "f.yaml"),
                          "must be fixed or robot");
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "version: 1", "version: 7"), "f.yaml"),
                          "the file is version 7");
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "0, 0, 1, 0.2,", "0, 0, 2, 0.2,"), "f.yaml"),
                          "not orthonormal");
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "    color_intrinsics: {width: 960, height: 540, fx: 530, fy: 530, cx: 479.5, cy: 269.5}\n", ""), "f.yaml"),
                          "has a color stream but no color intrinsics");
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "distortion: [0.09, -0.27, 0, 0, 0.09]", "distortion: [0.09, -0.27, 0]"), "f.yaml"),
                          "expected 0, 4, 5 or 8 coefficients");
    EXPECT_ERROR_CONTAINS(ReadNetworkYaml("/nonexistent/network.yaml"), "/nonexistent/network.yaml: no such YAML file");
    // A camera 1e10 m away (the top view's 1 m grid then looped for ever).
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "translation: [1, 2, 2.5]", "translation: [1e10, 2, 2.5]"), "f.yaml"),
                          "outside +-100000 m");
    // Image sizes past the limits (4-6 GB of buffers once a frame is read).
    EXPECT_ERROR_CONTAINS(ParseNetworkYaml(Replace(kGood, "{width: 960, height: 540,", "{width: 40000, height: 40000,"), "f.yaml"),
                          "larger than percept handles");
}

TEST(Intrinsics, ReadsPerceptRosAndPclFormats) {
    test::TempDir dir;
    const Intrinsics k(512, 424, 363.2, 363.1, 257.5, 203.2, {0.1, -0.2, 0.001, 0.002, 0.03});
    WriteIntrinsics(dir / "k.yaml", k);
    EXPECT_EQ(ReadIntrinsics(dir / "k.yaml"), k);
    EXPECT_ERROR_CONTAINS(ReadIntrinsics(dir / "k.yaml", {640, 480}), "intrinsics are for 512x424 images");

    test::WriteText(dir / "ros.yaml", R"(image_width: 640
image_height: 480
camera_name: rgb
camera_matrix: {rows: 3, cols: 3, data: [525, 0, 319.5, 0, 526, 239.5, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [0.1, 0, 0, 0, 0]}
)");
    const Intrinsics ros = ReadIntrinsics(dir / "ros.yaml");
    EXPECT_EQ(ros.width(), 640);
    EXPECT_DOUBLE_EQ(ros.fy(), 526);
    EXPECT_DOUBLE_EQ(ros.distortion()[0], 0.1);

    test::WriteText(dir / "pcl.xml", "<depth><focal_length_x>525</focal_length_x><focal_length_y>525"
                                     "</focal_length_y><principal_point_x>320</principal_point_x>"
                                     "<principal_point_y>240</principal_point_y></depth>");
    EXPECT_DOUBLE_EQ(ReadIntrinsics(dir / "pcl.xml", {640, 480}).cx(), 320);
    EXPECT_ERROR_CONTAINS(ReadIntrinsics(dir / "pcl.xml"), "has no image size");
    EXPECT_ERROR_CONTAINS(ReadIntrinsics(dir / "pcl.xml", {640, 480}, "rgb"), "no closed <rgb> section");
    // A section of 200 KB, and an unclosed one (std::regex overflowed the stack on both), and a
    // section name that is not depth or rgb (it was pasted into a regex).
    test::WriteText(dir / "big.xml", "<depth>" + std::string(200000, ' ') +
                                         "<focal_length_x>525</focal_length_x><focal_length_y>525</focal_length_y>"
                                         "<principal_point_x>320</principal_point_x><principal_point_y>240"
                                         "</principal_point_y></depth>");
    EXPECT_DOUBLE_EQ(ReadIntrinsics(dir / "big.xml", {640, 480}).fx(), 525);
    test::WriteText(dir / "open.xml", "<depth>" + std::string(200000, 'x'));
    EXPECT_ERROR_CONTAINS(ReadIntrinsics(dir / "open.xml", {640, 480}), "no closed <depth> section");
    EXPECT_ERROR_CONTAINS(ReadIntrinsics(dir / "pcl.xml", {640, 480}, "("), "must be 'depth' or 'rgb'");
    test::WriteText(dir / "nan.xml", "<depth><focal_length_x>525 x</focal_length_x></depth>");
    EXPECT_ERROR_CONTAINS(ReadIntrinsics(dir / "nan.xml", {640, 480}), "no numeric <focal_length_x>");
    test::WriteText(dir / "bad.yaml", "{width: 640, height: 480, fx: 1, fy: 1, cx: 1, cy: 1, skew: 0}");
    EXPECT_ERROR_CONTAINS(ReadIntrinsics(dir / "bad.yaml"), "unknown key 'skew'");
}

TEST(Intrinsics, ReadsTheRealKinect2CameraInfo) {
    PERCEPT_REQUIRE_DATA(dir, "fallen_person_pcd");
    const Intrinsics k = ReadIntrinsics(dir / "ir_camera_info.yaml");
    EXPECT_EQ(k.width(), 512);
    EXPECT_EQ(k.height(), 424);
    EXPECT_NEAR(k.fx(), 363.2384, 1e-3);
    EXPECT_NEAR(k.cy(), 203.2089, 1e-3);
    EXPECT_FALSE(k.HasDistortion());
}

}  // namespace
}  // namespace percept::io

namespace percept::io {
namespace {

TEST(NetworkYaml, TheDocumentedExampleParses) {
    const NetworkInfo net =
        ReadNetworkYaml(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/network.example.yaml");
    ASSERT_EQ(net.cameras.size(), 2u);
    EXPECT_EQ(net.name, "office-4cam");
    EXPECT_EQ(net.cameras[1].mount, Mount::kRobot);
}

}  // namespace
}  // namespace percept::io
