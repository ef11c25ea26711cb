// The person classifier on real photos (eval person-classifier): the windows, the ROC area on
// hand-made scores, and the real annotated photos with the PCL desk frame.
#include "TestSupport.hpp"

#include "percept/detect/PclPeople.hpp"
#include "percept/eval/Keypoints2D.hpp"
#include "percept/eval/PersonWindows.hpp"
#include "percept/nn/ModelPath.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

namespace percept::test {
namespace {

TEST(PersonWindows, SlidingBoxesStayInsideTheImageWithTheirShape) {
    const auto boxes = detect::SlidingPersonBoxes(640, 480, {0.5, 0.1}, 0.4, 64);
    // 0.1 x 480 = 48 px is under 64 px: only the 240 px boxes (96 wide), 60 px and 48 px steps.
    // x: 0, 48, ..., 528 (12 positions, 528 + 96 <= 640); y: 0, 60, ..., 240 (5 positions).
    ASSERT_EQ(boxes.size(), 12u * 5u);
    for (const auto& b : boxes) {
        EXPECT_DOUBLE_EQ(b[3], 240);
        EXPECT_DOUBLE_EQ(b[2], 96);
        EXPECT_GE(b[0], 0);
        EXPECT_LE(b[0] + b[2], 640);
        EXPECT_LE(b[1] + b[3], 480);
    }
    EXPECT_TRUE(detect::SlidingPersonBoxes(50, 50, {0.9}, 2.0, 10).empty());  // wider than the image
    const detect::PersonWindow w = detect::WindowOfBox({10, 20, 40, 100});
    EXPECT_EQ(w.top, Eigen::Vector2d(30, 20));
    EXPECT_EQ(w.bottom, Eigen::Vector2d(30, 120));
    EXPECT_EQ(w.centre, Eigen::Vector2d(30, 70));
}

TEST(PersonWindows, RocAreaAndAcceptanceOnHandMadeScores) {
    eval::ClassifierWindowScores s;
    s.threshold = 2;
    s.people = {1, 3};
    s.desk = {0, 2};
    s.background = {3};
    // Pairs (person > negative): 1 beats 0; 3 beats 0 and 2 and ties 3 (half): 3.5 of 6.
    EXPECT_DOUBLE_EQ(s.Auc(), 3.5 / 6);
    EXPECT_DOUBLE_EQ(s.Accepted(s.people), 0.5);
    EXPECT_DOUBLE_EQ(s.Accepted(s.desk), 0.5);  // 2 >= 2
    EXPECT_DOUBLE_EQ(s.Accepted({}), 0.0);
    s.desk.clear();
    s.background.clear();
    EXPECT_DOUBLE_EQ(s.Auc(), 0.0);  // no negatives: undefined, reported as 0
}

// The real photos: the 8 whole, upright annotated people of pose2d_mmpose, the desk frame
// without people and the photos' backgrounds. PCL's classifier (trained on real people) must
// keep rejecting nearly every real negative and rank people above them: the bounds are
// regression alarms under the measured 1.5 % and 0.932 (docs/results-person-classifier.md).
TEST(PersonWindows, RealPhotosAndTheDeskFrame) {
    PERCEPT_REQUIRE_DATA(pose, "pose2d_mmpose");
    PERCEPT_REQUIRE_DATA(pcl, "pcl_people");
    const auto desk = pcl / "derived" / "grabber_frame_20121214T142255.814212_rgb.png";
    const auto windows = eval::RealPersonWindows(pose, {desk});
    std::size_t people = 0, desk_windows = 0;
    for (const auto& w : windows) {
        people += w.person;
        desk_windows += w.source == "desk";
    }
    EXPECT_EQ(people, 8u);
    EXPECT_EQ(desk_windows, 60u);
    std::vector<eval::NamedClassifier> named;
    named.push_back({"pcl", detect::LoadPclPersonClassifier(pcl / "trainedLinearSVMForPeopleDetectionWithHOG.yaml"), -1.5f});
    if (const auto shipped = nn::TryFindModelFile("percept/person_hog_color.yaml"); !shipped.empty())
        named.push_back({"percept", detect::HogSvmClassifier::Load(shipped), 0.f});
    const auto r = eval::ScorePersonWindows(windows, named);
    const auto& p = r.classifiers[0];
    EXPECT_EQ(p.people.size(), 8u);
    EXPECT_EQ(p.Accepted(p.desk), 0.0);
    EXPECT_LT(p.Accepted(p.background), 0.05);
    EXPECT_GT(p.Auc(), 0.9);
    std::cout << eval::PersonWindowMarkdown(r);
}

// The standing box from a pose (body proportions, not fitted) against the annotated boxes of
// the whole, upright people of pose2d_mmpose, their annotated keypoints as the pose. COCO's
// boxes enclose hair, raised arms and loose clothes: measured, the rule's head top lies on
// average 7.5 % of the height below the annotated top and its soles 5.7 % above the annotated
// bottom (at most 13 %). The bounds (15 % each, 10 % on average) are regression alarms.
TEST(PersonWindows, StandingBoxFromPoseAgreesWithTheAnnotatedBoxes) {
    PERCEPT_REQUIRE_DATA(pose, "pose2d_mmpose");
    const eval::PersonWindowSelection sel;
    int n = 0;
    double top_sum = 0, bottom_sum = 0;
    for (const auto& [set, files] : eval::Pose2dSets(pose))
        for (const auto& file : files)
            for (const auto& im : eval::LoadKeypointAnnotations(file))
                for (const auto& p : im.people) {
                    if (p.box[3] < sel.min_height_px || p.box[3] / p.box[2] < sel.min_aspect) continue;
                    Skeleton2D s;
                    for (int j = 0; j < kNumCocoJoints; ++j) {
                        s.joints[j].pixel = p.keypoints[j];
                        s.joints[j].valid = p.visibility[j] > 0;
                    }
                    const auto box = detect::StandingBoxFromPose(s);
                    if (!box) continue;
                    const double h = p.box[3];
                    const double top = ((*box)[1] - p.box[1]) / h, bottom = ((*box)[1] + (*box)[3] - p.box[1] - h) / h;
                    std::cout << fmt::format("{} {}: top {:+.3f}, bottom {:+.3f} of the height\n", set,
                                             im.file.filename().string(), top, bottom);
                    EXPECT_LT(std::abs(top), 0.15);
                    EXPECT_LT(std::abs(bottom), 0.15);
                    top_sum += std::abs(top);
                    bottom_sum += std::abs(bottom);
                    ++n;
                }
    ASSERT_GE(n, 6);
    EXPECT_LT(top_sum / n, 0.10);
    EXPECT_LT(bottom_sum / n, 0.10);
    std::cout << fmt::format("{} people: mean |top| {:.3f}, mean |bottom| {:.3f} of the height\n", n, top_sum / n,
                             bottom_sum / n);
}

TEST(PersonWindows, StandingBoxNeedsEyesShouldersAndAnklesInOrder) {
    Skeleton2D s;
    auto set = [&](Joint j, double x, double y) { s[j] = {{x, y}, 1.f, true}; };
    set(Joint::kLeftEye, 100, 100);
    set(Joint::kLeftShoulder, 100, 150);
    EXPECT_FALSE(detect::StandingBoxFromPose(s));  // no ankle
    set(Joint::kLeftAnkle, 100, 500);
    const auto box = detect::StandingBoxFromPose(s);
    ASSERT_TRUE(box);
    EXPECT_NEAR((*box)[1], 100 - 0.54 * 50, 1e-9);
    EXPECT_NEAR((*box)[1] + (*box)[3], 500 + 0.043 * 400, 1e-9);
    EXPECT_NEAR((*box)[0] + (*box)[2] / 2, 100, 1e-9);
    set(Joint::kLeftAnkle, 100, 120);  // ankles above the shoulders: lying or upside down
    EXPECT_FALSE(detect::StandingBoxFromPose(s));
}

}  // namespace
}  // namespace percept::test
