#include "percept/fall/FallDetector.hpp"
#include "percept/fall/FallPipeline.hpp"

#include "percept/cloud/CloudGenerator.hpp"
#include "percept/io/PointCloudIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/train/FallData.hpp"
#include "percept/train/FallTraining.hpp"
#include "percept/sim/Simulator.hpp"

#include "TestSupport.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace percept::fall {
namespace {

struct Rendered {
    PointCloud cloud;
    Isometry3d T_world_cam;
    Intrinsics K;
};

Rendered Render(train::SceneFamily family, std::uint64_t seed, std::size_t view) {
    sim::Simulator sim(train::LyingScene(family, seed, 3));
    const CameraInfo& cam = sim.network().cameras.at(view);
    const sim::SimFrame sf = sim.Render(view, 0, 4.0);
    Rendered r;
    cloud::CloudConfig cc;
    cc.depth_unit_m = cam.depth_unit_m;
    cloud::CloudGenerator(*cam.depth, cc).Process(sf.frame.depth, nullptr, nullptr, r.cloud);
    r.T_world_cam = sf.frame.T_world_cam;
    r.K = *cam.depth;
    return r;
}

TEST(FallDetector, SegmentsALyingSceneIntoPatchesWithFiniteFeatures) {
    const Rendered in = Render(train::SceneFamily::kOpen, 3, 0);
    FallDetector det;
    const FallResult r = det.Segment(in.cloud, in.T_world_cam);
    ASSERT_EQ(r.status, FallStatus::kOk);
    EXPECT_TRUE(r.near_floor || r.far_floor);
    EXPECT_GT(r.floor_points, 1000u);
    ASSERT_GT(r.patches.size(), 10u);
    std::size_t finite = 0;
    for (const Patch& p : r.patches) {
        bool ok = true;
        for (float f : p.features) ok = ok && std::isfinite(f);
        finite += ok;
        EXPECT_GE(p.centroid.z(), 0.0f);
        EXPECT_LE(p.centroid.z(), 0.75f);
        EXPECT_GE(p.size(), static_cast<std::size_t>(det.config().min_patch_points));
    }
    EXPECT_EQ(finite, r.patches.size());
}

TEST(FallDetector, BadFramesGiveAStatusAndNoDetections) {
    FallDetector det;
    const Isometry3d T = sim::LookAt({0, 0, 1.1}, {2, 0, 0.1});
    // Empty cloud, all-NaN cloud.
    EXPECT_EQ(det.Detect(PointCloud(), T).status, FallStatus::kNoDepth);
    EXPECT_EQ(det.Detect(PointCloud(512, 424), T).status, FallStatus::kNoDepth);
    // A wall 1 m in front of a level camera: depth everywhere, no floor.
    PointCloud wall(64, 48);
    for (int v = 0; v < 48; ++v)
        for (int u = 0; u < 64; ++u) wall.SetPoint(static_cast<std::size_t>(v) * 64 + u, Eigen::Vector3f((u - 32) * 0.02f, (v - 24) * 0.02f, 1.0f));
    const FallResult r = det.Detect(wall, sim::LookAt({0, 0, 1.1}, {2, 0, 1.1}));
    EXPECT_EQ(r.status, FallStatus::kNoFloor);
    EXPECT_EQ(r.Detections(), 0u);
    EXPECT_TRUE(r.patches.empty());
    // NaN and infinite points mixed into a real frame change nothing about the status.
    Rendered in = Render(train::SceneFamily::kCluttered, 2, 0);
    for (std::size_t i = 0; i < in.cloud.size(); i += 7) in.cloud.SetPoint(i, Eigen::Vector3f(NAN, 1, INFINITY));
    EXPECT_EQ(det.Detect(in.cloud, in.T_world_cam).status, FallStatus::kOk);
}

TEST(FallDetector, InvalidSettingsAndModelsOfTheWrongKindThrow) {
    FallDetectorConfig bad;
    bad.stride = 0;
    EXPECT_THROW(FallDetector{bad}, Error);
    bad = {};
    bad.seed_m = 0.01;
    EXPECT_THROW(FallDetector{bad}, Error);
    TrainingSet set;
    set.features = 9;
    for (int i = 0; i < 20; ++i) {
        std::vector<float> row(9, static_cast<float>(i % 2));
        set.Add(row, i % 2 == 0);
    }
    SvmParams p;
    p.grid_search = false;
    auto cluster = std::make_shared<FallModel>(FallModel::TrainSvm(ModelKind::kCluster, set, p));
    EXPECT_THROW(FallDetector({}, cluster, nullptr), Error);  // a cluster model as classifier 1
    EXPECT_NO_THROW(FallDetector({}, nullptr, cluster));
}

TEST(FallDetector, PclDefaultStagesFindTheSameFloorAndSimilarPatches) {
    const Rendered in = Render(train::SceneFamily::kOpen, 5, 1);
    FallDetector fast;
    FallDetectorConfig pc;
    pc.pcl_stages = true;
    FallDetector ref(pc);
    const FallResult a = fast.Segment(in.cloud, in.T_world_cam), b = ref.Segment(in.cloud, in.T_world_cam);
    ASSERT_EQ(a.status, FallStatus::kOk);
    ASSERT_EQ(b.status, FallStatus::kOk);
    // Every second pixel: about a quarter of the points, as many patches within 30 %.
    EXPECT_NEAR(double(a.patches.size()), double(b.patches.size()), 0.3 * double(b.patches.size()));
}

// The robot pitched by 5 degrees (about a horizontal axis through the camera): the prior floor
// frame is then 5 degrees off the real floor, 35 cm at 4 m. Points are taken into the frame of
// the fitted plane that covers them, so every pixel gets the same height, and the patches the
// same normal angles, as without the tilt; the supervoxel grid is not rotation invariant, so
// patches are compared as distributions.
TEST(FallDetector, ATiltedPriorGivesTheSameHeightsAndPatches) {
    const Rendered in = Render(train::SceneFamily::kOpen, 3, 0);
    const Eigen::Vector3d cam = in.T_world_cam.translation();
    const Eigen::Vector3d axis = in.T_world_cam.linear() * Eigen::Vector3d::UnitX();  // image x
    Isometry3d pitch = Isometry3d::Identity();
    pitch.linear() = Eigen::AngleAxisd(5.0 * M_PI / 180, Eigen::Vector3d(axis.x(), axis.y(), 0).normalized()).toRotationMatrix();
    pitch.translation() = cam - pitch.linear() * cam;
    FallDetectorConfig c;
    c.keep_pixels = true;
    FallDetector det(c);
    const FallResult flat = det.Segment(in.cloud, in.T_world_cam);
    const FallResult tilted = det.Segment(in.cloud, pitch * in.T_world_cam);
    ASSERT_EQ(flat.status, FallStatus::kOk);
    ASSERT_EQ(tilted.status, FallStatus::kOk);
    EXPECT_NEAR(double(tilted.floor_points), double(flat.floor_points), 0.05 * double(flat.floor_points));
    EXPECT_NEAR(double(tilted.roi_points), double(flat.roi_points), 0.05 * double(flat.roi_points));
    EXPECT_NEAR(double(tilted.patches.size()), double(flat.patches.size()), 0.15 * double(flat.patches.size()));
    // The height of each pixel both keep.
    std::map<int, float> height;
    for (std::size_t i = 0; i < flat.points.size(); ++i) height[flat.pixels[i]] = flat.points[i].z();
    std::vector<float> diff;
    for (std::size_t i = 0; i < tilted.points.size(); ++i)
        if (const auto it = height.find(tilted.pixels[i]); it != height.end())
            diff.push_back(std::abs(it->second - tilted.points[i].z()));
    ASSERT_GT(diff.size(), flat.points.size() / 2);
    std::sort(diff.begin(), diff.end());
    EXPECT_LT(diff[diff.size() / 2], 0.01f);
    EXPECT_LT(diff[diff.size() * 95 / 100], 0.03f);
    // The patches' mean normal angle (feature 3) as a distribution.
    auto sorted = [](const FallResult& r) {
        std::vector<float> v;
        for (const Patch& p : r.patches) v.push_back(p.features[3]);
        std::sort(v.begin(), v.end());
        return v;
    };
    const auto a = sorted(flat), b = sorted(tilted);
    for (double q : {0.25, 0.5, 0.75})
        EXPECT_NEAR(a[static_cast<std::size_t>(q * (a.size() - 1))], b[static_cast<std::size_t>(q * (b.size() - 1))], 0.05)
            << "quantile " << q;
}

// The shipped models, or a skip.
struct Shipped {
    std::shared_ptr<const FallModel> patch, cluster;
};
std::optional<Shipped> LoadShipped() {
    const auto p = nn::TryFindModelFile("percept/fall_patch_svm.yaml");
    const auto c = nn::TryFindModelFile("percept/fall_cluster_svm.yaml");
    if (p.empty() || c.empty()) return std::nullopt;
    return Shipped{std::make_shared<FallModel>(FallModel::Load(p, ModelKind::kPatch)),
                   std::make_shared<FallModel>(FallModel::Load(c, ModelKind::kCluster))};
}

// A real cluster (IR optical frame, floor at y ~ 1.2 m) in the floor frame, as `percept fall
// classify` takes it.
std::vector<Eigen::Vector3f> ToFloorFrame(const PointCloud& c) {
    std::vector<Eigen::Vector3f> pts;
    for (std::size_t i = 0; i < c.size(); ++i) pts.push_back(c.Point(i));
    return ClusterToFloorFrame(pts, false);
}

// With the shipped models, the 5-degree pitch changes no decision: the same people are found
// lying, at the same places.
TEST(FallDetector, ATiltedPriorFindsTheSameFallenPeople) {
    const auto models = LoadShipped();
    if (!models) GTEST_SKIP() << "shipped fall models not found";
    FallDetector det({}, models->patch, models->cluster);
    std::size_t found = 0;
    for (std::uint64_t seed : {3u, 4u}) {
        const Rendered in = Render(train::SceneFamily::kOpen, seed, 0);
        const Eigen::Vector3d cam = in.T_world_cam.translation();
        const Eigen::Vector3d axis = in.T_world_cam.linear() * Eigen::Vector3d::UnitX();
        Isometry3d pitch = Isometry3d::Identity();
        pitch.linear() =
            Eigen::AngleAxisd(5.0 * M_PI / 180, Eigen::Vector3d(axis.x(), axis.y(), 0).normalized()).toRotationMatrix();
        pitch.translation() = cam - pitch.linear() * cam;
        const FallResult flat = det.Detect(in.cloud, in.T_world_cam);
        const FallResult tilted = det.Detect(in.cloud, pitch * in.T_world_cam);
        EXPECT_EQ(tilted.Detections(), flat.Detections()) << "seed " << seed;
        found += flat.Detections();
        for (const FallCandidate& a : flat.candidates) {
            if (!a.accepted) continue;
            double best = 1e9;
            for (const FallCandidate& b : tilted.candidates)
                if (b.accepted) best = std::min(best, (a.position - b.position).head<2>().norm());
            EXPECT_LT(best, 0.25) << "seed " << seed;
        }
    }
    EXPECT_GT(found, 0u);  // the scenes hold lying people the models find
}

TEST(FallDetector, RealLyingPeopleAreFallenAndTheSameBodyStandingIsNot) {
    const auto dir = test::SharedData("fallen_person_pcd");
    if (!dir) GTEST_SKIP() << "../shared/data/fallen_person_pcd not found (see tests/README)";
    const auto models = LoadShipped();
    if (!models) GTEST_SKIP() << "shipped fall models not found";
    FallDetector det({}, models->patch, models->cluster);
    int files = 0;
    for (const char* name : {"fallen_person_0000.pcd", "fallen_person_0003.pcd", "fallen_person_0113.pcd",
                             "fallen_person_0216.pcd"}) {
        SCOPED_TRACE(name);
        const std::vector<Eigen::Vector3f> body = ToFloorFrame(io::ReadPcd(*dir / name));
        ASSERT_GT(body.size(), 2000u);
        FallResult r = det.SegmentPoints(body);
        det.Classify(r);
        ASSERT_FALSE(r.patches.empty());
        float best = -1e9f;
        for (const auto& c : r.candidates) best = std::max(best, c.accepted ? c.score : -1e9f);
        EXPECT_EQ(r.Detections(), 1u) << "best score " << best;
        // The same body standing (either end down), the ROI (0.7 m) cut.
        for (bool other_end : {false, true}) {
            SCOPED_TRACE(other_end ? "other end down" : "one end down");
            FallResult s = det.SegmentPoints(train::StandUp(body, other_end));
            det.Classify(s);
            EXPECT_EQ(s.Detections(), 0u);
        }
        ++files;
    }
    EXPECT_EQ(files, 4);
}


// A patch of 20 points in a 10 cm square around (x, y), 0.2 m above the floor.
void AddPatch(FallResult& r, float x, float y) {
    Patch p;
    p.begin = r.points.size();
    for (int i = 0; i < 20; ++i)
        r.points.emplace_back(x + 0.05f * static_cast<float>(i % 5 - 2) / 2, y + 0.05f * static_cast<float>(i / 5 - 2) / 2, 0.2f);
    p.end = r.points.size();
    p.centroid = Eigen::Vector3f(x, y, 0.2f);
    r.patches.push_back(p);
}

TEST(FallDetector, ClustersLongerThanAPersonAreSplitAtTheGap) {
    // A lying person: patches every 0.15 m along x from 0 to 1.8 m. Clutter: a chain of patches
    // starting 0.9 m past the feet (within the 1 m linkage) and running 1.2 m on.
    FallResult r;
    std::vector<int> all;
    for (int i = 0; i <= 12; ++i) AddPatch(r, 0.15f * static_cast<float>(i), 0.f);
    const int person = static_cast<int>(r.patches.size());
    for (int i = 0; i <= 6; ++i) AddPatch(r, 2.7f + 0.2f * static_cast<float>(i), 0.f);
    for (int i = 0; i < static_cast<int>(r.patches.size()); ++i) all.push_back(i);

    FallDetectorConfig off;
    off.max_cluster_length_m = 0;
    ASSERT_EQ(GroupPatches(r, all, off).size(), 1u);  // the seed's 1 m single linkage: one 3.9 m cluster

    const auto groups = GroupPatches(r, all, FallDetectorConfig{});
    ASSERT_EQ(groups.size(), 2u);
    for (const auto& g : groups) {
        const bool is_person = g.front() < person;
        EXPECT_EQ(g.size(), is_person ? 13u : 7u);
        for (int pi : g) EXPECT_EQ(pi < person, is_person);
    }

    // A person alone (1.8 m + the patch) is never split, even with a tight bound on length
    // that stops at min_split_tolerance_m.
    std::vector<int> only(all.begin(), all.begin() + person);
    EXPECT_EQ(GroupPatches(r, only, FallDetectorConfig{}).size(), 1u);
    FallDetectorConfig tight;
    tight.max_cluster_length_m = 1.0;
    tight.min_split_tolerance_m = 0.2;  // 1.0 -> 0.5 -> 0.25 m: patches 0.15 m apart stay linked
    EXPECT_EQ(GroupPatches(r, only, tight).size(), 1u);

    EXPECT_TRUE(GroupPatches(r, {}, FallDetectorConfig{}).empty());
    EXPECT_THROW(GroupPatches(r, {static_cast<int>(r.patches.size())}, FallDetectorConfig{}), percept::Error);
}

TEST(FallDetector, CandidatesLieWhereTheirMostPersonLikePatchesAre) {
    // A lying person (patches 0..1.8 m along x, classifier-1 score 2) tied by the linkage to
    // clutter that classifier 1 barely calls positive (score 0.1, 2.7..3.9 m).
    FallResult r;
    std::vector<int> all;
    for (int i = 0; i <= 12; ++i) AddPatch(r, 0.15f * static_cast<float>(i), 0.f), r.patches.back().score = 2.f;
    for (int i = 0; i <= 6; ++i) AddPatch(r, 2.7f + 0.2f * static_cast<float>(i), 0.f), r.patches.back().score = 0.1f;
    for (int i = 0; i < static_cast<int>(r.patches.size()); ++i) all.push_back(i);
    const Obb box = FloorAlignedObb(r.points);
    ASSERT_NEAR(box.center.x(), 1.95, 0.05);

    const Eigen::Vector3d p = CandidatePosition(r, all, box, FallDetectorConfig{});
    EXPECT_NEAR(p.x(), 0.9, 0.02) << "the clutter's weight is (0.1 / 2)^2 of a person patch's";
    EXPECT_NEAR(p.y(), 0.0, 1e-6);
    EXPECT_EQ(p.z(), 0.0);

    FallDetectorConfig seed;
    seed.weighted_position = false;
    EXPECT_NEAR(CandidatePosition(r, all, box, seed).x(), box.center.x(), 1e-9);
    // No patch scored above 0 (or a NaN score): the box centre.
    for (auto& patch : r.patches) patch.score = -1.f;
    r.patches[0].score = std::numeric_limits<float>::quiet_NaN();
    EXPECT_NEAR(CandidatePosition(r, all, box, FallDetectorConfig{}).x(), box.center.x(), 1e-9);
    EXPECT_THROW(CandidatePosition(r, {static_cast<int>(r.patches.size())}, box, FallDetectorConfig{}), percept::Error);
}

TEST(FallPipeline, ConfirmsAPersonSeenAtTwoHertzOnceAndLateOrRepeatedFramesChangeNothingElse) {
    const auto models = LoadShipped();
    if (!models) GTEST_SKIP() << "shipped fall models not found";
    const Rendered in = Render(train::SceneFamily::kOpen, 3, 0);
    const FallResult single = FallDetector({}, models->patch, models->cluster).Detect(in.cloud, in.T_world_cam);
    ASSERT_GE(single.Detections(), 1u) << "the view shows a lying person";

    // Free map around the scene: everything verified; a fully occupied one: nothing is.
    OccupancyGrid free_map(200, 200, 0.1, {-10, -10, 0}), wall(200, 200, 0.1, {-10, -10, 0});
    for (int y = 0; y < 200; ++y)
        for (int x = 0; x < 200; ++x) free_map.at(x, y) = 0, wall.at(x, y) = 100;
    auto at = [](int k) { return Stamp{1'000'000'000'000} + Stamp{k} * 500'000'000; };  // 2 Hz

    FallPipeline pipe(FallDetector({}, models->patch, models->cluster), MapVerifier(free_map));
    std::size_t confirmed = 0;
    for (int k = 0; k < 12; ++k)  // 6 s; every frame arrives twice
        for (int twice = 0; twice < 2; ++twice)
            confirmed += pipe.Process(in.cloud, in.T_world_cam, Isometry3d::Identity(), at(k)).confirmed.size();
    // A late frame (older stamp) is processed without moving the validation clock back.
    confirmed += pipe.Process(in.cloud, in.T_world_cam, Isometry3d::Identity(), at(0)).confirmed.size();
    EXPECT_EQ(confirmed, 0u) << "nothing is validated before the first 10 s";
    EXPECT_EQ(pipe.frames(), 25u);
    EXPECT_EQ(pipe.detections(), 25u * single.Detections());
    EXPECT_EQ(pipe.map_rejected(), 0u);
    const auto falls = pipe.Finish();
    ASSERT_EQ(falls.size(), 1u) << "one person, reported once";
    EXPECT_EQ(pipe.validator().confirmed().size(), 1u);
    EXPECT_TRUE(pipe.Finish().empty()) << "a second finish reports nothing again";

    FallPipeline walled(FallDetector({}, models->patch, models->cluster), MapVerifier(wall));
    for (int k = 0; k < 12; ++k) walled.Process(in.cloud, in.T_world_cam, Isometry3d::Identity(), at(k));
    EXPECT_EQ(walled.map_rejected(), walled.detections());
    EXPECT_GT(walled.detections(), 0u);
    EXPECT_TRUE(walled.Finish().empty());

    FallPipeline unused(FallDetector({}, models->patch, models->cluster), std::nullopt);
    EXPECT_TRUE(unused.Finish().empty());
}

}  // namespace
}  // namespace percept::fall
