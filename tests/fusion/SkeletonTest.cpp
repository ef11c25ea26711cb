// The depth-only skeleton on simulated people (truth known) and on real depth (labels only).
#include "TestSupport.hpp"

#include "percept/cloud/CloudGenerator.hpp"
#include "percept/detect/GroundPlane.hpp"
#include "percept/detect/PeopleDetector.hpp"
#include "percept/fusion/BodyParts.hpp"
#include "percept/fusion/DepthSkeleton.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/io/Calibration.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/sim/Scenario.hpp"
#include "percept/sim/Simulator.hpp"
#include "percept/train/BodyPartTraining.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace percept::fusion {
namespace {

std::filesystem::path Scenario(const std::string& name) {
    return std::filesystem::path(PERCEPT_SOURCE_DIR) / "config" / "scenarios" / (name + ".yaml");
}

std::shared_ptr<const BodyPartForest> ShippedForest() {
    const auto path = nn::TryFindModelFile("percept/body_parts_forest.bpf");
    if (path.empty()) return nullptr;
    return std::make_shared<const BodyPartForest>(BodyPartForest::Load(path));
}

double MeanJointError(const Skeleton3D& est, const Skeleton3D& truth, int* n_out = nullptr) {
    const Joint joints[] = {Joint::kLeftShoulder, Joint::kRightShoulder, Joint::kLeftElbow, Joint::kRightElbow,
                            Joint::kLeftWrist,    Joint::kRightWrist,    Joint::kLeftHip,   Joint::kRightHip,
                            Joint::kLeftKnee,     Joint::kRightKnee,     Joint::kLeftAnkle, Joint::kRightAnkle};
    double sum = 0;
    int n = 0;
    for (Joint j : joints)
        if (est[j].valid && truth[j].valid) sum += (est[j].position - truth[j].position).norm(), ++n;
    if (n_out) *n_out = n;
    return n ? sum / n : std::numeric_limits<double>::infinity();
}

TEST(PeopleDetector, PersonMaskCoversTheTruePersonIncludingTheFeet) {
    const sim::Simulator sim(sim::LoadScenario(Scenario("office-4cam")));
    const auto frames = train::RenderInstant(sim, 4.0);
    const sim::SimFrame& f = frames[0];
    cloud::CloudGenerator gen(*f.frame.camera->depth);
    PointCloud pc;
    gen.Process(f.frame.depth, nullptr, nullptr, pc);
    detect::PeopleDetectorConfig dc;
    dc.person_mask = true;
    detect::PeopleDetector det(*f.frame.camera->depth, dc);
    const auto r = det.Detect(pc, nullptr, detect::Plane::FromCalibration(f.frame.T_world_cam));
    ASSERT_FALSE(r.people.empty());
    ASSERT_EQ(r.mask.width(), pc.width());
    // Every well-seen true person: the mask that covers most of them, its overlap, their feet.
    std::map<int, int> truth_pixels;
    for (std::size_t i = 0; i < r.mask.size(); ++i)
        if (f.truth.person_ids.data()[i] > 0 && f.frame.depth.data()[i] != 0) ++truth_pixels[f.truth.person_ids.data()[i]];
    int checked = 0;
    for (const auto& [id, truth] : truth_pixels) {
        if (truth < 1000) continue;
        std::map<int, int> votes;
        for (std::size_t i = 0; i < r.mask.size(); ++i)
            if (f.truth.person_ids.data()[i] == id && r.mask.data()[i] > 0) ++votes[r.mask.data()[i]];
        ASSERT_FALSE(votes.empty()) << "person " << id << " is in no mask";
        const int m = std::max_element(votes.begin(), votes.end(), [](auto& x, auto& y) { return x.second < y.second; })->first;
        int mask = 0, both = 0, feet = 0;
        for (std::size_t i = 0; i < r.mask.size(); ++i) {
            if (r.mask.data()[i] != m) continue;
            ++mask;
            if (f.truth.person_ids.data()[i] != id) continue;
            ++both;
            const int part = f.truth.parts.data()[i];
            feet += part == static_cast<int>(Part::kFootLeft) || part == static_cast<int>(Part::kFootRight);
        }
        const double iou = double(both) / double(truth + mask - both);
        EXPECT_GT(iou, 0.8) << "person " << id;
        EXPECT_GT(feet, 0) << "person " << id << ": the feet below the floor margin are in the mask";
        ++checked;
    }
    EXPECT_GE(checked, 1);
    // Without the option there is no mask.
    detect::PeopleDetector plain(*f.frame.camera->depth);
    EXPECT_TRUE(plain.Detect(pc, nullptr, detect::Plane::FromCalibration(f.frame.T_world_cam)).mask.empty());
}

// The joint logic with perfect labels: the true parts rendered into the frontal virtual image.
TEST(DepthSkeleton, TrueLabelsGiveJointsNearTheTruth) {
    const sim::Simulator sim(sim::LoadScenario(Scenario("office-4cam")));
    const auto forest = ShippedForest();
    double sum = 0, sum_offset = 0;
    int people = 0;
    for (double t : {3.0, 9.0, 15.0}) {
        const auto frames = train::RenderInstant(sim, t);
        const auto views = train::TruthViews(sim, frames, 500);
        for (const auto& person : sim.TruthAt(t).people) {
            std::vector<Eigen::Vector3f> world;
            std::vector<std::uint8_t> parts;
            for (const auto& v : views)
                if (v.person_id == person.id)
                    for (std::size_t i = 0; i < v.parts.size(); ++i) {
                        world.push_back((v.view.T_world_cam * v.view.points_cam[i].cast<double>()).cast<float>());
                        parts.push_back(v.parts[i]);
                    }
            if (world.size() < 2000) continue;
            FacingHints hints;
            hints.velocity = train::TruthFacing(person.skeleton);
            hints.min_speed_mps = 0;
            const VirtualViewConfig vc;
            const auto frontal = FrontalTransform(world, hints, vc);
            ASSERT_TRUE(frontal);
            const Isometry3d T_world_vcam = frontal->T_frontal_world.inverse() * VirtualCameraPose(vc);
            const Intrinsics K(512, 424, 365, 365, 255.5, 211.5);
            VirtualImage img;
            RenderDepth(world, parts, K, T_world_vcam.inverse(), vc, img);
            const Skeleton3D sk = EstimateJoints(img.depth, img.labels, nullptr, K, T_world_vcam, vc.far_m);
            int n = 0;
            const double e = MeanJointError(sk, person.skeleton, &n);
            if (forest) {  // the offsets measured at training bring the joints inside the body
                JointEstimatorConfig jc;
                jc.offsets = forest->joint_offsets();
                sum_offset += MeanJointError(EstimateJoints(img.depth, img.labels, nullptr, K, T_world_vcam, vc.far_m, jc),
                                             person.skeleton);
            }
            EXPECT_GE(n, 4) << "person " << person.id << " at " << t;
                        sum += e;
            ++people;
        }
    }
    ASSERT_GT(people, 3);
    // Surface centroids sit a few centimetres off the joints inside the body: bounded
    // independently of the forest, from the body model's limb radii (0.04-0.15 m).
    EXPECT_LT(sum / people, 0.12);
    if (forest) {
        EXPECT_LT(sum_offset, sum);
    }
}

TEST(DepthSkeleton, BadInputGivesAStatusNotACrash) {
    const auto forest = ShippedForest();
    if (!forest) GTEST_SKIP() << "models/percept/body_parts_forest.bpf not found";
    const DepthSkeletonEstimator est(forest);
    const Intrinsics K(512, 424, 365, 365, 255.5, 211.5);
    EXPECT_EQ(est.EstimateFused({}, FacingHints{}).status, DepthSkeletonStatus::kNoPoints);
    PersonView nan{"c", Isometry3d::Identity(), K, std::vector<Eigen::Vector3f>(5000, Eigen::Vector3f::Constant(NAN))};
    EXPECT_EQ(est.EstimateFused(std::vector<PersonView>{nan}, FacingHints{}).status, DepthSkeletonStatus::kNoPoints);
    EXPECT_EQ(est.EstimateSingle(nan, FacingHints{}).status, DepthSkeletonStatus::kNoPoints);
    // A person behind the camera or outside the image renders nothing.
    PersonView behind{"c", Isometry3d::Identity(), K, {}};
    for (int i = 0; i < 2000; ++i) behind.points_cam.emplace_back(0.005f * (i % 40), 0.005f * (i / 40), -2.0f);
    EXPECT_EQ(est.EstimateSingle(behind, FacingHints{}).status, DepthSkeletonStatus::kEmptyImage);
    EXPECT_ERROR_CONTAINS(DepthSkeletonEstimator(nullptr), "needs a body-part forest");
}

struct SimPeople {
    std::unique_ptr<sim::Simulator> sim;
    std::vector<train::LabelledView> views;
    GroundTruthFrame truth;
};
SimPeople At(const std::string& scenario, double t) {
    SimPeople s;
    s.sim = std::make_unique<sim::Simulator>(sim::LoadScenario(Scenario(scenario)));
    s.views = train::TruthViews(*s.sim, train::RenderInstant(*s.sim, t), 500);
    s.truth = s.sim->TruthAt(t);
    return s;
}
// One person's views of an instant.
std::vector<PersonView> ViewsOf(const SimPeople& s, std::int64_t person) {
    std::vector<PersonView> views;
    for (const auto& v : s.views)
        if (v.person_id == person) views.push_back(v.view);
    return views;
}

TEST(DepthSkeleton, TwoPeopleInOneClusterAreRefusedNotMerged) {
    const auto forest = ShippedForest();
    if (!forest) GTEST_SKIP() << "models/percept/body_parts_forest.bpf not found";
    const DepthSkeletonEstimator est(forest);
    const SimPeople s = At("office-4cam", 6.0);
    // Two different people of one camera given as one person's points.
    const train::LabelledView* a = nullptr;
    const train::LabelledView* b = nullptr;
    for (const auto& v : s.views)
        for (const auto& w : s.views)
            if (v.camera == w.camera && v.person_id != w.person_id && !a) a = &v, b = &w;
    ASSERT_TRUE(a && b);
    PersonView both = a->view;
    both.points_cam.insert(both.points_cam.end(), b->view.points_cam.begin(), b->view.points_cam.end());
    const auto r = est.EstimateSingle(both, FacingHints{});
    EXPECT_EQ(r.status, DepthSkeletonStatus::kNotOnePerson) << ToString(r.status);
    EXPECT_EQ(r.skeleton.CountValid(), 0);
    // In the fused path, the view that holds both is left out when the others agree.
    std::vector<PersonView> views;
    for (const auto& v : s.views)
        if (v.person_id == a->person_id && v.camera != a->camera) views.push_back(v.view);
    if (views.size() >= 2) {
        views.push_back(both);
        const auto f = est.EstimateFused(views, FacingHints{});
        EXPECT_EQ(f.views_left_out, 1);
    }
}

// kRegression: the bound was read off the shipped forest's own output on these instants
// (office-4cam at its own seed; the forest was trained on other renders of its scripts, seed
// + 3000): it flags a worse forest or a broken path, it does not prove accuracy
// (docs/results-skeleton.md does, on more frames and on held-out scenarios).
constexpr double kRegressionFusedErrorM = 0.20;

TEST(DepthSkeleton, ShippedForestFusedSkeletonsNearTheTruth) {
    const auto forest = ShippedForest();
    if (!forest) GTEST_SKIP() << "models/percept/body_parts_forest.bpf not found";
    const DepthSkeletonEstimator est(forest);
    double sum = 0;
    int n = 0;
    for (double t : {4.0, 12.0}) {
        const SimPeople s = At("office-4cam", t);
        for (const auto& person : s.truth.people) {
            const std::vector<PersonView> views = ViewsOf(s, person.id);
            if (views.empty()) continue;
            FacingHints hints;
            hints.previous = train::TruthFacing(person.skeleton);
            const auto r = est.EstimateFused(views, hints);
            ASSERT_TRUE(r.ok()) << ToString(r.status);
            EXPECT_EQ(r.cameras + r.views_left_out, static_cast<int>(views.size()));  // or too few points of a view
            EXPECT_GE(r.cameras, 1);
            EXPECT_GE(r.skeleton.CountValid(), 8);
            sum += MeanJointError(r.skeleton, person.skeleton);
            ++n;
        }
    }
    ASSERT_GT(n, 2);
    EXPECT_LT(sum / n, kRegressionFusedErrorM);
}

// dark-2cam's two cameras hang on one wall: a person walking away shows both only their back.
// The virtual camera then looks at the back (the forest sees its mirror image), and the joints
// still lie on the person.
TEST(DepthSkeleton, APersonSeenOnlyFromBehindIsRenderedFromBehind) {
    const auto forest = ShippedForest();
    if (!forest) GTEST_SKIP() << "models/percept/body_parts_forest.bpf not found";
    const DepthSkeletonEstimator est(forest);
    int behind = 0, front = 0;
    double sum = 0;
    for (double t : {2.0, 6.0, 10.0, 14.0, 18.0}) {
        const SimPeople s = At("dark-2cam", t);
        for (const auto& person : s.truth.people) {
            const std::vector<PersonView> views = ViewsOf(s, person.id);
            if (views.size() < 2) continue;
            const Eigen::Vector2d facing = train::TruthFacing(person.skeleton);
            const auto chest = person.skeleton.MeanPosition({Joint::kChest});
            ASSERT_TRUE(chest);
            bool all_behind = true;
            for (const auto& v : views) all_behind = all_behind && SeenFromBehind(facing, *chest, v.T_world_cam.translation());
            FacingHints hints;
            hints.previous = facing;
            const auto r = est.EstimateFused(views, hints);
            if (!r.ok()) continue;
            EXPECT_EQ(r.flipped, all_behind) << "t " << t << " person " << person.id;
            if (r.flipped) {
                ++behind;
                sum += MeanJointError(r.skeleton, person.skeleton);
                // The virtual camera stands behind the person: on the far side from their facing.
                const Eigen::Vector3d cam = r.T_world_image.translation();
                EXPECT_LT((cam - *chest).head<2>().dot(facing), 0.0);
            } else {
                ++front;
            }
        }
    }
    ASSERT_GT(behind, 0);
    ASSERT_GT(front, 0);
    EXPECT_LT(sum / behind, kRegressionFusedErrorM);
}

// A facing cue 50° off (a turn the velocity lags behind): the shoulders and hips the forest
// finds turn the frontal view back towards the truth (DepthSkeletonConfig::refine_facing_deg).
TEST(DepthSkeleton, ItsOwnJointsCorrectAFacingCueThatIsOff) {
    const auto forest = ShippedForest();
    if (!forest) GTEST_SKIP() << "models/percept/body_parts_forest.bpf not found";
    DepthSkeletonConfig off_config;
    off_config.refine_facing_deg = 0;
    const DepthSkeletonEstimator refine(forest), plain(forest, off_config);
    double angle_refined = 0, angle_plain = 0;
    int n = 0, refined = 0;
    for (double t : {4.0, 12.0, 20.0}) {
        const SimPeople s = At("office-4cam", t);
        for (const auto& person : s.truth.people) {
            const std::vector<PersonView> views = ViewsOf(s, person.id);
            if (views.empty()) continue;
            const Eigen::Vector2d truth = train::TruthFacing(person.skeleton);
            for (double off : {50.0, -50.0}) {
                FacingHints hints;
                hints.previous = Eigen::Rotation2Dd(off * M_PI / 180) * truth;
                const auto a = refine.EstimateFused(views, hints), b = plain.EstimateFused(views, hints);
                if (!a.ok() || !b.ok()) continue;
                angle_refined += std::acos(std::clamp(a.frontal.facing.dot(truth), -1.0, 1.0)) * 180 / M_PI;
                angle_plain += std::acos(std::clamp(b.frontal.facing.dot(truth), -1.0, 1.0)) * 180 / M_PI;
                refined += a.facing_refined;
                EXPECT_FALSE(b.facing_refined);
                ++n;
            }
        }
    }
    ASSERT_GT(n, 6);
    EXPECT_NEAR(angle_plain / n, 50.0, 1e-6);
    EXPECT_GT(refined, n / 2);
    EXPECT_LT(angle_refined / n, 30.0) << "refined " << refined << " of " << n;
}

// Real depth: URFD fall-01 frame 70, a person walking towards a Kinect v1. The PNG's depth
// scale is not documented; 0.1 mm per count gives a 1.9 m person and a floor 1 m below the
// camera (SOURCES.md: the camera is about 1 m high). The person's window was read off the image
// by eye: x 330-450, y 45-335.
TEST(RealData, ForestLabelsARealStandingPersonHeadAboveTorsoAboveFeet) {
    PERCEPT_REQUIRE_DATA(dir, "urfd_fall01_depth");
    const auto forest = ShippedForest();
    if (!forest) GTEST_SKIP() << "models/percept/body_parts_forest.bpf not found";
    const DepthImage raw = io::ReadImage16(dir / "fall-01-cam0-d-070.png");
    const Intrinsics K(640, 480, 575, 575, 319.5, 239.5);
    cloud::CloudConfig cc;
    cc.depth_unit_m = 1e-4;
    cloud::CloudGenerator gen(K, cc);
    PointCloud pc;
    gen.Process(raw, nullptr, nullptr, pc);
    detect::PeopleDetectorConfig dc;
    dc.person_mask = true;
    dc.ground.camera_height_prior_m = 1.0;
    detect::PeopleDetector det(K, dc);
    const auto r = det.Detect(pc, nullptr, std::nullopt);
    ASSERT_FALSE(r.mask.empty()) << detect::ToString(r.status);
    // The candidate most inside the annotated window.
    int best = -1, best_in = 0;
    for (std::size_t p = 0; p < r.people.size(); ++p) {
        int in = 0;
        for (int y = 45; y <= 335; ++y)
            for (int x = 330; x <= 450; ++x) in += r.mask(x, y) == p + 1;
        if (in > best_in) best_in = in, best = static_cast<int>(p);
    }
    ASSERT_GE(best, 0);
    ASSERT_GT(best_in, 3000);
    PersonView v{"urfd", Isometry3d::Identity(), K, {}};
    for (std::size_t i = 0; i < r.mask.size(); ++i)
        if (r.mask.data()[i] == best + 1) v.points_cam.push_back(pc.Point(i));
    const DepthSkeletonEstimator est(forest);
    const auto res = est.EstimateSingle(v, FacingHints{});
    // Mean image row of each part group.
    const auto row = [&](std::initializer_list<Part> parts) {
        double s = 0;
        int n = 0;
        for (int y = 0; y < res.labels.height(); ++y)
            for (int x = 0; x < res.labels.width(); ++x)
                for (Part p : parts)
                    if (res.labels(x, y) == static_cast<int>(p)) s += y, ++n;
        return n > 30 ? s / n : std::numeric_limits<double>::quiet_NaN();
    };
    const double head = row({Part::kHeadLeft, Part::kHeadRight});
    const double torso = row({Part::kChestLeft, Part::kChestRight, Part::kHipLeft, Part::kHipRight});
    const double feet = row({Part::kFootLeft, Part::kFootRight, Part::kShinLeft, Part::kShinRight});
    ASSERT_TRUE(std::isfinite(head) && std::isfinite(torso) && std::isfinite(feet)) << head << " " << torso << " " << feet;
    EXPECT_LT(head, torso);  // image rows grow downwards
    EXPECT_LT(torso, feet);
    EXPECT_GT(feet, 250);  // near the floor, which meets the person's feet at about row 330
}

}  // namespace
}  // namespace percept::fusion
