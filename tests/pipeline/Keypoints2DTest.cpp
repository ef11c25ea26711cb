// 2D keypoint scoring (COCO's OKS and greedy matching) on exact hand-made annotations, broken
// files, and PoseNet on the real annotated photos.
#include "TestSupport.hpp"

#include "percept/eval/Keypoints2D.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/pose/MoveNet.hpp"
#include "percept/pose/PoseNet.hpp"

#include <fmt/format.h>

namespace percept::test {
namespace {

// A 17-keypoint COCO file with one 640x480 image and the given people ([x, y, v] * 17 each).
std::string CocoJson(const std::vector<std::vector<double>>& people, const std::string& area = "\"area\": 10000,") {
    std::string anns;
    for (std::size_t i = 0; i < people.size(); ++i)
        anns += fmt::format("{}{{\"id\": {}, \"image_id\": 7, {} \"bbox\": [0, 0, 100, 200], \"keypoints\": [{}]}}",
                            i ? ", " : "", i + 1, area, fmt::join(people[i], ", "));
    return R"({"images": [{"id": 7, "file_name": "a.jpg", "width": 640, "height": 480}], "annotations": [)" + anns +
           R"(], "categories": [{"keypoints": ["nose", "left_eye", "right_eye", "left_ear", "right_ear",
           "left_shoulder", "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
           "right_hip", "left_knee", "right_knee", "left_ankle", "right_ankle"]}]})";
}

std::vector<double> PersonAt(double x0) {
    std::vector<double> kp;
    for (int j = 0; j < 17; ++j) kp.insert(kp.end(), {x0 + 3.0 * j, 10.0 * j, j == 3 ? 0.0 : 2.0});
    return kp;
}

Skeleton2D Detection(const std::vector<double>& kp, double dx, float score) {
    Skeleton2D s;
    for (int j = 0; j < kNumCocoJoints; ++j) {
        s.joints[j].pixel = {kp[3 * j] + dx, kp[3 * j + 1]};
        s.joints[j].valid = true;
    }
    s.score = score;
    return s;
}

TEST(Keypoints2D, OksAndGreedyMatchingAsCoco) {
    TempDir dir;
    WriteText(dir / "a.json", CocoJson({PersonAt(100), PersonAt(400)}));
    const auto images = eval::LoadKeypointAnnotations(dir / "a.json");
    ASSERT_EQ(images.size(), 1u);
    ASSERT_EQ(images[0].people.size(), 2u);
    EXPECT_EQ(images[0].people[0].labelled, 16);  // one keypoint unlabelled
    const auto& p = images[0].people[0];
    EXPECT_NEAR(eval::Oks(p, Detection(PersonAt(100), 0, 1)), 1.0, 1e-12);
    // Every keypoint d = 5 px off: OKS = mean over labelled of exp(-25 / (2 * 10000 * (2 sigma)^2)).
    const double sig[17] = {0.026, 0.025, 0.025, 0.035, 0.035, 0.079, 0.079, 0.072, 0.072,
                            0.062, 0.062, 0.107, 0.107, 0.087, 0.087, 0.089, 0.089};
    double expect = 0;
    for (int j = 0; j < 17; ++j)
        if (j != 3) expect += std::exp(-25.0 / (2 * 10000 * 4 * sig[j] * sig[j])) / 16;
    EXPECT_NEAR(eval::Oks(p, Detection(PersonAt(100), 5, 1)), expect, 1e-12);
    // The first person found, then again (drawn twice), the second missed, a pose of nobody.
    const auto s = eval::ScoreImage(images[0], {Detection(PersonAt(100), 1, 0.9f), Detection(PersonAt(100), 2, 0.8f),
                                                Detection(PersonAt(250), 0, 0.7f)});
    EXPECT_EQ(s.annotated, 2u);
    EXPECT_EQ(s.matched, 1u);
    EXPECT_EQ(s.duplicates, 1u);
    EXPECT_EQ(s.unmatched, 1u);
    EXPECT_GT(s.MeanOks(), 0.9);
}

TEST(Keypoints2D, CrowdPoseMapsItsBodyKeypointsAndBrokenFilesAreErrors) {
    TempDir dir;
    std::vector<double> kp;
    for (int j = 0; j < 14; ++j) kp.insert(kp.end(), {10.0 * j, 5.0 * j, 2.0});
    WriteText(dir / "c.json",
              fmt::format(R"({{"images": [{{"id": 1, "file_name": "c.jpg", "width": 10, "height": 10}}],
              "annotations": [{{"id": 1, "image_id": 1, "bbox": [0, 0, 50, 100], "keypoints": [{}]}}],
              "categories": [{{"keypoints": ["left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
              "left_wrist", "right_wrist", "left_hip", "right_hip", "left_knee", "right_knee", "left_ankle",
              "right_ankle", "head", "neck"]}}]}})",
                          fmt::join(kp, ", ")));
    const auto c = eval::LoadKeypointAnnotations(dir / "c.json");
    ASSERT_EQ(c[0].people.size(), 1u);
    EXPECT_EQ(c[0].people[0].labelled, 12);  // head and neck left out
    EXPECT_NEAR(c[0].people[0].area, 0.53 * 50 * 100, 1e-9);
    EXPECT_EQ(c[0].people[0].box, Eigen::Vector4d(0, 0, 50, 100));
    EXPECT_EQ(c[0].people[0].keypoints[5], Eigen::Vector2d(0, 0));    // left shoulder first
    EXPECT_EQ(c[0].people[0].keypoints[16], Eigen::Vector2d(110, 55)); // right ankle 12th
    WriteText(dir / "bad.json", CocoJson({{1, 2, 3}}));
    EXPECT_ERROR_CONTAINS(eval::LoadKeypointAnnotations(dir / "bad.json"), "3 keypoint values, not 51");
    WriteText(dir / "bad.json", "{\"images\": [");
    EXPECT_ERROR_CONTAINS(eval::LoadKeypointAnnotations(dir / "bad.json"), "bad.json");
    EXPECT_ERROR_CONTAINS(eval::LoadKeypointAnnotations(dir / "none.json"), "no such annotation file");
    WriteText(dir / "a.json", CocoJson({PersonAt(100)}));
    EXPECT_ERROR_CONTAINS(eval::ScoreEstimator(dir / "a.json", [](const ColorImage&) { return std::vector<Skeleton2D>{}; }),
                          "a.jpg");  // the image is missing
}

// PoseNet on the 21 annotated people of pose2d_mmpose. The TF.js reference (letterboxed, 385)
// matches 17; the floor below is a regression alarm set under the measured 17
// (docs/results-pose2d.md). No person may be drawn twice.
TEST(Keypoints2D, PoseNetOnRealAnnotatedPhotos) {
    PERCEPT_REQUIRE_DATA(dir, "pose2d_mmpose");
    if (nn::TryFindModelFile(nn::kPoseNetModel).empty()) GTEST_SKIP() << "PoseNet not found: run scripts/fetch-models.sh";
    pose::PoseNetEstimator est;
    eval::KeypointScore all;
    for (const char* set : {"coco/test_coco.json", "ochuman/test_ochuman.json", "crowdpose/test_crowdpose.json"})
        for (const auto& r : eval::ScoreEstimator(dir / set, [&](const ColorImage& rgb) { return est.Estimate(rgb); }))
            all += r.score;
    EXPECT_EQ(all.annotated, 21u);
    EXPECT_GE(all.matched, 16u);
    EXPECT_EQ(all.duplicates, 0u);
    EXPECT_GT(all.MeanOks(), 0.65);
}

// MoveNet, the default, through the same runner as `percept eval pose2d`: 18 of 21 measured
// (docs/results-pose2d.md); the floor is a regression alarm set under it.
TEST(Keypoints2D, MoveNetOnRealAnnotatedPhotosThroughTheEvalRunner) {
    TempDir empty;
    EXPECT_ERROR_CONTAINS(eval::RunPose2d(empty.path(), [](const ColorImage&) { return std::vector<Skeleton2D>{}; }),
                          "holds no folder");
    PERCEPT_REQUIRE_DATA(dir, "pose2d_mmpose");
    if (nn::TryFindModelFile(nn::kMoveNetModel).empty()) GTEST_SKIP() << "MoveNet not found: run scripts/fetch-models.sh";
    pose::MoveNetEstimator est;
    const auto r = eval::RunPose2d(dir, [&](const ColorImage& rgb) { return est.Estimate(rgb); });
    ASSERT_EQ(r.sets.size(), 3u);
    EXPECT_EQ(r.total.annotated, 21u);
    EXPECT_GE(r.total.matched, 17u);
    EXPECT_EQ(r.total.duplicates, 0u);
    EXPECT_GT(r.total.MeanOks(), 0.65);
    const std::string md = eval::Pose2dMarkdown(r);
    EXPECT_NE(md.find("| **all** | | | **21** |"), std::string::npos) << md;
}

}  // namespace
}  // namespace percept::test
