// People detection: the ground plane, clusters, the classifier file, and bad input.
#include "percept/cloud/CloudGenerator.hpp"
#include "percept/detect/ClassifierImage.hpp"
#include "percept/detect/FrameDetector.hpp"
#include "percept/detect/PeopleDetector.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/sim/Simulator.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

namespace percept::detect {
namespace {

sim::Simulator& Office() {
    static sim::Simulator sim([] {
        auto s = sim::LoadScenario(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/office-4cam.yaml");
        s.duration_s = 12;
        return s;
    }(), sim::SimOptions{.labels = false});
    return sim;
}

PointCloud CloudOf(const sim::SimFrame& f) {
    cloud::CloudGenerator gen(*f.frame.camera->depth);
    PointCloud pc;
    gen.Process(f.frame.depth, nullptr, nullptr, pc);
    return pc;
}

// A cloud from points given in the camera frame, organized on K (one point per pixel, nearest
// wins).
PointCloud Organize(const std::vector<Eigen::Vector3f>& pts, const Intrinsics& K) {
    PointCloud pc(K.width(), K.height());
    for (const auto& p : pts) {
        if (p.z() <= 0.1f) continue;
        const Eigen::Vector2d px = K.Project(p.cast<double>());
        const int u = static_cast<int>(px.x()), v = static_cast<int>(px.y());
        if (u < 0 || v < 0 || u >= K.width() || v >= K.height()) continue;
        const std::size_t i = std::size_t(v) * K.width() + u;
        if (!pc.IsValid(i) || pc.z()[i] > p.z()) pc.SetPoint(i, p);
    }
    return pc;
}

Intrinsics Kinect2() { return Intrinsics(512, 424, 365.0, 365.0, 256.0, 212.0); }

// A camera 2.5 m above the floor, looking down by `pitch` (world z up).
Isometry3d Pose(double pitch_deg) {
    const double a = pitch_deg * std::numbers::pi / 180;
    Eigen::Matrix3d R;  // camera x = world x, camera z = forward and down, camera y = down
    const Eigen::Vector3d z(0, std::cos(a), -std::sin(a)), x(1, 0, 0);
    R.col(0) = x;
    R.col(2) = z;
    R.col(1) = z.cross(x);
    Isometry3d T = Isometry3d::Identity();
    T.linear() = R;
    T.translation() = Eigen::Vector3d(0, 0, 2.5);
    return T;
}

std::vector<Eigen::Vector3f> Floor(const Isometry3d& T_world_cam, double size) {
    std::vector<Eigen::Vector3f> pts;
    const Isometry3d T_cam_world = T_world_cam.inverse();
    for (double x = -size; x <= size; x += 0.02)
        for (double y = 0.3; y <= 2 * size; y += 0.02) pts.push_back((T_cam_world * Eigen::Vector3d(x, y, 0)).cast<float>());
    return pts;
}

TEST(GroundPlane, FromCalibrationGivesHeightsAboveTheWorldFloor) {
    const Isometry3d T = Pose(35);
    const Plane p = Plane::FromCalibration(T);
    EXPECT_NEAR(p.CameraHeight(), 2.5, 1e-12);
    for (const Eigen::Vector3d& w : {Eigen::Vector3d(1, 2, 0), Eigen::Vector3d(-1, 3, 1.7)})
        EXPECT_NEAR(p.Height(T.inverse() * w), w.z(), 1e-9);
}

TEST(GroundPlane, RansacFindsTheSimulatedFloorAndTracksIt) {
    auto& sim = Office();
    const auto f = sim.Render(0, 60, 2.0);
    const PointCloud pc = CloudOf(f);
    PeopleDetectorConfig cfg;
    cfg.ground.camera_height_prior_m = 2.5;
    PeopleDetector det(*f.frame.camera->depth, cfg);
    const auto r = det.Detect(pc, nullptr, std::nullopt);
    ASSERT_EQ(r.status, DetectStatus::kOk);
    EXPECT_EQ(r.ground, GroundStatus::kEstimated);
    const Plane truth = Plane::FromCalibration(f.frame.T_world_cam);
    EXPECT_LT(std::acos(std::min(1.0, r.plane->normal.dot(truth.normal))) * 180 / std::numbers::pi, 1.5);
    EXPECT_NEAR(r.plane->d, truth.d, 0.03);
    const auto r2 = det.Detect(CloudOf(sim.Render(0, 61, 2.033)), nullptr, std::nullopt);
    EXPECT_EQ(r2.ground, GroundStatus::kTracked);
    EXPECT_NEAR(r2.plane->d, truth.d, 0.03);
}

TEST(PeopleDetector, FindsTheSimulatedPeopleWithTheShippedClassifier) {
    const auto file = nn::TryFindModelFile("percept/person_hog_color.yaml");
    ASSERT_FALSE(file.empty()) << "models/percept/person_hog_color.yaml is part of the source tree";
    const auto classifier = HogSvmClassifier::Load(file);
    auto& sim = Office();
    std::size_t tp = 0, fn = 0, fp = 0;
    Image<std::uint8_t> buffer;
    for (std::size_t cam = 0; cam < sim.network().cameras.size(); ++cam) {
        PeopleDetector det(*sim.network().cameras[cam].depth, {}, classifier);
        for (double t = 1.0; t < 12; t += 1.0) {
            const auto f = sim.Render(cam, static_cast<std::int64_t>(t * 30), t);
            ByteImage image;
            ASSERT_EQ(ClassifierImage(f.frame, ImageKind::kNone, buffer, image), ImageKind::kColor);
            const auto r = det.Detect(CloudOf(f), &image, Plane::FromCalibration(f.frame.T_world_cam));
            ASSERT_EQ(r.status, DetectStatus::kOk);
            const auto truth = sim.TruthAt(t);
            std::vector<bool> found(truth.people.size(), false);
            for (const auto& d : r.people) {
                const Eigen::Vector3d w = f.frame.T_world_cam * d.top_cam;
                bool hit = false;
                for (std::size_t i = 0; i < truth.people.size(); ++i)
                    if ((truth.people[i].position.head<2>() - w.head<2>()).norm() < 0.5) hit = true, found[i] = true;
                fp += !hit;
            }
            for (std::size_t i = 0; i < truth.people.size(); ++i) {
                bool well_seen = false;
                for (const auto& pp : f.truth.people) {
                    int n = 0;
                    for (const auto& j : pp.joints) n += j.state == JointProjection::kVisible;
                    const auto& nose = pp.joints[0];
                    const int u = int(nose.pixel.x()), v = int(nose.pixel.y());
                    const bool has_depth = nose.state == JointProjection::kVisible && f.frame.depth.View().Contains(u, v) &&
                                           f.frame.depth.data()[std::size_t(v) * f.frame.depth.width() + u] > 0;
                    if (pp.id == truth.people[i].id && n >= 14 && has_depth) well_seen = true;
                }
                if (well_seen) (found[i] ? tp : fn)++;
            }
        }
    }
    std::cout << "office-4cam, 4 cameras x 11 frames: " << tp << " found, " << fn << " missed, " << fp
              << " false detections\n";
    EXPECT_GT(tp, 45u);
    EXPECT_GE(double(tp) / double(tp + fn), 0.8);  // measured 54 of 63 (2026-12-16)
    EXPECT_LE(double(fp) / double(tp + fp), 0.08);  // measured 2 of 56 (3 of 57 before the thickness check)
}

TEST(PeopleDetector, NoValidDepthIsAStatusNotACrash) {
    PeopleDetector det(Kinect2());
    PointCloud pc(512, 424);
    const auto r = det.Detect(pc, nullptr, Plane::FromCalibration(Pose(30)));
    EXPECT_EQ(r.status, DetectStatus::kNoDepth);
    EXPECT_TRUE(r.people.empty());
    PointCloud empty;
    EXPECT_EQ(det.Detect(empty, nullptr, std::nullopt).status, DetectStatus::kNoDepth);
}

TEST(PeopleDetector, ACameraLookingAtAWallFindsNoFloor) {
    std::vector<Eigen::Vector3f> wall;
    for (double x = -2; x <= 2; x += 0.01)
        for (double y = -1.5; y <= 1.5; y += 0.01) wall.emplace_back(float(x), float(y), 1.8f);
    PeopleDetector det(Kinect2());
    const auto r = det.Detect(Organize(wall, Kinect2()), nullptr, std::nullopt);
    EXPECT_EQ(r.status, DetectStatus::kNoFloor);
    EXPECT_TRUE(r.people.empty());
}

TEST(PeopleDetector, AWrongCameraHeightPriorFindsNoFloor) {
    const Isometry3d T = Pose(40);
    const PointCloud pc = Organize(Floor(T, 4), Kinect2());
    PeopleDetectorConfig right, wrong;
    right.ground.camera_height_prior_m = 2.5;
    wrong.ground.camera_height_prior_m = 1.2;
    EXPECT_EQ(PeopleDetector(Kinect2(), right).Detect(pc, nullptr, std::nullopt).ground, GroundStatus::kEstimated);
    const auto r = PeopleDetector(Kinect2(), wrong).Detect(pc, nullptr, std::nullopt);
    EXPECT_EQ(r.status, DetectStatus::kNoFloor);
    EXPECT_TRUE(r.people.empty());
}

TEST(PeopleDetector, AWarehouseOfPersonSizedClutterIsAStatusAndDoesNotStall) {
    const Isometry3d T = Pose(30);
    const Isometry3d T_cam_world = T.inverse();
    std::vector<Eigen::Vector3f> pts = Floor(T, 5);
    // 1520 posts 1.7 m tall, 0.2 m wide, on a 0.35 m grid (a warehouse of person-sized clutter).
    for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 38; ++j)
            for (double z = 0; z < 1.7; z += 0.03)
                for (double a = 0; a <= 0.2; a += 0.04)
                    for (double b = 0; b <= 0.2; b += 0.04)
                        pts.push_back(
                            (T_cam_world * Eigen::Vector3d(-7 + 0.35 * i + a, 1 + 0.35 * j + b, z)).cast<float>());
    const PointCloud pc = Organize(pts, Kinect2());
    PeopleDetectorConfig cfg;
    cfg.min_points = 5;
    PeopleDetector det(Kinect2(), cfg);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = det.Detect(pc, nullptr, Plane::FromCalibration(T));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << r.clusters << " clusters, " << r.candidates.size() << " candidates in " << s * 1000 << " ms\n";
    EXPECT_GT(r.clusters, 100u);
    EXPECT_EQ(r.status, DetectStatus::kClutter);
    EXPECT_TRUE(r.people.empty());
}

TEST(PeopleDetector, InvalidSettingsAreErrors) {
    PeopleDetectorConfig c;
    c.voxel_size_m = 0;
    EXPECT_ERROR_CONTAINS(PeopleDetector(Kinect2(), c), "voxel_size_m");
    c = {};
    c.min_height_m = 2.5;
    EXPECT_ERROR_CONTAINS(PeopleDetector(Kinect2(), c), "height limits");
}

TEST(PersonClassifier, SavesAndLoadsAndRejectsBadFiles) {
    test::TempDir dir;
    std::vector<float> w(HogSvmClassifier::HogSize(), 0.01f);
    w[7] = -0.5f;
    HogSvmClassifier c(w, 0.25f, "color", "test");
    c.Save(dir / "c.yaml");
    const auto back = HogSvmClassifier::Load(dir / "c.yaml");
    EXPECT_EQ(back->weights(), w);
    EXPECT_FLOAT_EQ(back->bias(), 0.25f);
    EXPECT_EQ(back->image_kind(), "color");

    EXPECT_ERROR_CONTAINS(HogSvmClassifier::Load(dir / "missing.yaml"), "not found");
    test::WriteText(dir / "bad.yaml", "descriptor: [unclosed\n");
    EXPECT_ERROR_CONTAINS(HogSvmClassifier::Load(dir / "bad.yaml"), "not valid YAML");
    std::string text = test::ReadText(dir / "c.yaml");
    test::WriteText(dir / "short.yaml", text.substr(0, text.size() / 2) + "]\n");
    EXPECT_ERROR_CONTAINS(HogSvmClassifier::Load(dir / "short.yaml"), "truncated");
    test::WriteText(dir / "pcl.yaml", "window_height: 128\nwindow_width: 64\nb: 1.0\nweights: [0.1, 0.2]\n");
    EXPECT_ERROR_CONTAINS(HogSvmClassifier::Load(dir / "pcl.yaml"), "PCL");
    test::WriteText(dir / "other.yaml", "name: something else\n");
    EXPECT_ERROR_CONTAINS(HogSvmClassifier::Load(dir / "other.yaml"), "not a percept person classifier");
}

TEST(PersonClassifier, WindowsFollowPclsGeometryAndEdgesAreBlack) {
    Image<std::uint8_t> img(200, 200, 1, 255);
    const ByteImage view(img.data(), 200, 200, 1);
    PersonWindow w;
    w.top = {100, 40};
    w.bottom = {100, 160};
    w.centre = {100, 100};
    std::vector<std::uint8_t> px;
    ASSERT_TRUE(ExtractWindow(view, w, px));
    EXPECT_EQ(px.size(), 64u * 128u);
    // 120 px of person = 75 % of the window height: all inside the image, all white.
    EXPECT_EQ(px[0], 255);
    // At the image corner, the part outside is black.
    w.top = {0, -60};
    w.bottom = {0, 60};
    w.centre = {0, 0};
    ASSERT_TRUE(ExtractWindow(view, w, px));
    EXPECT_EQ(px[0], 0);
    EXPECT_EQ(px[127 * 64 + 63], 255);
    // No height: no window.
    w.bottom = w.top;
    EXPECT_FALSE(ExtractWindow(view, w, px));
    w.bottom = {1, std::nan("")};
    EXPECT_FALSE(ExtractWindow(view, w, px));
}

TEST(PersonClassifier, LinearSvmSeparatesSeparableData) {
    std::mt19937 rng(3);
    std::normal_distribution<float> n(0, 0.3f);
    std::vector<std::vector<float>> pos, neg;
    for (int i = 0; i < 200; ++i) {
        pos.push_back({1 + n(rng), n(rng), n(rng)});
        neg.push_back({-1 + n(rng), n(rng), n(rng)});
    }
    const LinearSvm svm = TrainLinearSvm(pos, neg, 1.0);
    ASSERT_EQ(svm.weights.size(), 3u);
    int right = 0;
    for (const auto& p : pos) right += svm.weights[0] * p[0] + svm.weights[1] * p[1] + svm.weights[2] * p[2] - svm.bias > 0;
    for (const auto& p : neg) right += svm.weights[0] * p[0] + svm.weights[1] * p[1] + svm.weights[2] * p[2] - svm.bias < 0;
    EXPECT_GE(right, 396);
    EXPECT_ERROR_CONTAINS(TrainLinearSvm(pos, {}, 1.0), "positives and negatives");
}

}  // namespace
}  // namespace percept::detect

namespace percept::detect {
namespace {

// The frame detector is the cloud generator, the classifier image and the detector wired once:
// it finds what they find by hand, and a depth image of the wrong size is "no depth".
TEST(FrameDetector, FindsWhatTheStagesFindByHandAndRefusesAWrongSizedDepth) {
    const sim::SimFrame f = Office().Render(0, 30, 1.0);
    const CameraInfo& cam = *f.frame.camera;
    const auto classifier = HogSvmClassifier::Load(nn::FindModelFile("percept/person_hog_color.yaml"));
    FrameDetector fd(*cam.depth, cam.depth_unit_m, {}, classifier, ImageKind::kColor);
    const auto ground = Plane::FromCalibration(f.frame.T_world_cam);
    const DetectResult a = fd.Detect(f.frame, ground);
    EXPECT_FALSE(fd.image().empty());

    cloud::CloudConfig cc;
    cc.depth_unit_m = cam.depth_unit_m;
    cloud::CloudGenerator gen(*cam.depth, cc);
    PointCloud pc;
    gen.Process(f.frame.depth, nullptr, nullptr, pc);
    Image<std::uint8_t> buffer;
    ByteImage image;
    ClassifierImage(f.frame, ImageKind::kColor, buffer, image);
    const DetectResult b = PeopleDetector(*cam.depth, {}, classifier).Detect(pc, &image, ground);
    ASSERT_EQ(a.people.size(), b.people.size());
    EXPECT_GT(a.people.size(), 0u);
    for (std::size_t i = 0; i < a.people.size(); ++i) {
        EXPECT_EQ(a.people[i].top_cam, b.people[i].top_cam);
        EXPECT_EQ(a.people[i].confidence, b.people[i].confidence);
    }
    Frame small = f.frame;
    small.depth = DepthImage(10, 10);
    EXPECT_EQ(fd.Detect(small, ground).status, DetectStatus::kNoDepth);
}

}  // namespace
}  // namespace percept::detect
