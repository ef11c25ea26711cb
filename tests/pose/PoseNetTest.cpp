// PoseNet on real photos (the six sample photos of @vladmandic/face-api) and its decoder.
#include "SamplePhotos.hpp"
#include "TestSupport.hpp"

#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/pose/PoseNet.hpp"

#include <map>

namespace percept::test {
namespace {

namespace fs = std::filesystem;

#define PERCEPT_REQUIRE_POSENET()                                                        \
    if (nn::TryFindModelFile(nn::kPoseNetModel).empty() ||                               \
        nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / "sample1.jpg").empty())    \
    GTEST_SKIP() << "PoseNet or the sample photos not found: run scripts/fetch-models.sh"

fs::path Sample(int i) { return SamplePhoto(i); }

TEST(PoseNet, CountsThePeopleInSixRealPhotos) {
    PERCEPT_REQUIRE_POSENET();
    pose::PoseNetEstimator est;
    ExpectSamplePeople(est, 5, [](const Skeleton2D& p, int i) {
        // Upright people in group photos: eyes above shoulders, shoulders above hips.
        auto above = [&](Joint a, Joint b) {
            if (p[a].valid && p[b].valid) {
                EXPECT_LT(p[a].pixel.y(), p[b].pixel.y()) << "sample" << i;
            }
        };
        above(Joint::kLeftEye, Joint::kLeftShoulder);
        above(Joint::kRightEye, Joint::kRightShoulder);
        above(Joint::kLeftShoulder, Joint::kLeftHip);
        above(Joint::kRightShoulder, Joint::kRightHip);
    });
}

// Synthetic heads: one person whose keypoints sit at known cells; the displacements point from
// each parent to its child (and back), the offsets refine within the cell.
pose::PoseNetOutputs SyntheticHeads(const std::vector<std::array<int, 2>>& people_cells, int size) {
    constexpr int kEdges[16][2] = {{0, 1}, {1, 3}, {0, 2}, {2, 4}, {0, 5}, {5, 7}, {7, 9}, {5, 11},
                                   {11, 13}, {13, 15}, {0, 6}, {6, 8}, {8, 10}, {6, 12}, {12, 14}, {14, 16}};
    pose::PoseNetOutputs o;
    o.output_stride = 16;
    o.heatmap = nn::Tensor({1, size, size, 17});
    std::fill(o.heatmap.data.begin(), o.heatmap.data.end(), -8.f);
    o.offsets = nn::Tensor({1, size, size, 34});
    o.fwd = nn::Tensor({1, size, size, 32});
    o.bwd = nn::Tensor({1, size, size, 32});
    auto at = [size](nn::Tensor& t, int y, int x, int c) -> float& {
        return t.data[(static_cast<std::size_t>(y) * size + x) * t.shape[3] + c];
    };
    for (const auto& origin : people_cells) {
        // Keypoint k of this person at cell (origin_y + k / 3, origin_x + k % 3), offset (+3, -2) px.
        auto cell = [&](int k) { return std::array<int, 2>{origin[0] + k / 3, origin[1] + k % 3}; };
        for (int k = 0; k < 17; ++k) {
            const auto c = cell(k);
            at(o.heatmap, c[0], c[1], k) = k == 0 ? 4.f : 1.f;
            at(o.offsets, c[0], c[1], k) = 3.f;
            at(o.offsets, c[0], c[1], k + 17) = -2.f;
        }
        for (int e = 0; e < 16; ++e) {
            const auto p = cell(kEdges[e][0]), ch = cell(kEdges[e][1]);
            at(o.fwd, p[0], p[1], e) = 16.f * (ch[0] - p[0]);
            at(o.fwd, p[0], p[1], e + 16) = 16.f * (ch[1] - p[1]);
            at(o.bwd, ch[0], ch[1], e) = 16.f * (p[0] - ch[0]);
            at(o.bwd, ch[0], ch[1], e + 16) = 16.f * (p[1] - ch[1]);
        }
    }
    return o;
}

TEST(PoseNetDecoder, FollowsDisplacementsAndOffsets) {
    const auto heads = SyntheticHeads({{2, 2}, {2, 12}}, 25);
    pose::PoseNetConfig cfg;
    const auto poses = pose::DecodePoseNet(heads, cfg);
    ASSERT_EQ(poses.size(), 2u);
    for (const auto& p : poses) {
        const int ox = p.joints[0].pixel.x() < 100 ? 2 : 12;
        for (int k = 0; k < 17; ++k) {
            EXPECT_TRUE(p.joints[k].valid) << k;
            EXPECT_NEAR(p.joints[k].pixel.y(), 16.0 * (2 + k / 3) + 3.0, 1e-4) << k;
            EXPECT_NEAR(p.joints[k].pixel.x(), 16.0 * (ox + k % 3) - 2.0, 1e-4) << k;
        }
        EXPECT_NEAR(p.score, (1 / (1 + std::exp(-4.0)) + 16 / (1 + std::exp(-1.0))) / 17, 1e-5);
    }
}

TEST(PoseNetDecoder, DuplicateSeedsGiveOnePose) {
    // Two adjacent strong cells for the nose of one person: the second seed lies within the NMS
    // radius and is suppressed.
    auto heads = SyntheticHeads({{2, 2}}, 25);
    heads.heatmap.data[(2 * 25 + 3) * 17 + 0] = 3.9f;
    heads.offsets.data[(2 * 25 + 3) * 34 + 17] = -15.f;  // lands 1 px from the first nose
    heads.offsets.data[(2 * 25 + 3) * 34 + 0] = 3.f;
    EXPECT_EQ(pose::DecodePoseNet(heads, {}).size(), 1u);
}

TEST(PoseNetDecoder, RejectsMismatchedHeads) {
    auto heads = SyntheticHeads({{2, 2}}, 25);
    heads.offsets = nn::Tensor({1, 25, 25, 17});
    EXPECT_ERROR_CONTAINS(pose::DecodePoseNet(heads, {}), "offset head must be 1xHxWx34");
    heads = SyntheticHeads({{2, 2}}, 25);
    heads.fwd = nn::Tensor({1, 13, 13, 32});
    EXPECT_ERROR_CONTAINS(pose::DecodePoseNet(heads, {}), "heads differ in size");
}

TEST(PoseNet, MissingOrTruncatedModelNamesTheFile) {
    pose::PoseNetConfig cfg;
    cfg.model = "no-such-dir/posenet.json";
    EXPECT_ERROR_CONTAINS(pose::PoseNetEstimator{cfg}, "scripts/fetch-models.sh");
    TempDir dir;
    WriteText(dir / "posenet.json", "{\"format\": \"graph-model\", \"modelTopology\": {\"node\": [");
    cfg.model = (dir / "posenet.json").string();
    EXPECT_ERROR_CONTAINS(pose::PoseNetEstimator{cfg}, "posenet.json is not valid JSON");
    cfg.model = pose::PoseNetConfig{}.model;
    cfg.input_sizes = {384};
    EXPECT_ERROR_CONTAINS(pose::PoseNetEstimator{cfg}, "16k + 1");
}

TEST(PoseNet, MultiScaleFindsTheSamePeople) {
    PERCEPT_REQUIRE_POSENET();
    pose::PoseNetConfig cfg;
    cfg.input_sizes = {385, 513};
    pose::PoseNetEstimator est(cfg);
    const auto people = est.Estimate(io::ReadColor(Sample(1)));
    EXPECT_EQ(people.size(), 3u);
}

// The margin around the documented threshold: the weakest true pose and the strongest pose
// below it, over the six photos (printed; the counting test above is the check).
TEST(PoseNet, ThresholdMargin) {
    PERCEPT_REQUIRE_POSENET();
    pose::PoseNetConfig cfg;
    cfg.pose_score_threshold = 0.f;
    pose::PoseNetEstimator est(cfg);
    const int truth[6] = {3, 3, 3, 4, 5, 4};
    float weakest_true = 1.f, strongest_false = 0.f;
    for (int i = 1; i <= 6; ++i) {
        const auto people = est.Estimate(io::ReadColor(Sample(i)));
        ASSERT_GE(static_cast<int>(people.size()), truth[i - 1]);
        weakest_true = std::min(weakest_true, people[truth[i - 1] - 1].score);
        if (static_cast<int>(people.size()) > truth[i - 1])
            strongest_false = std::max(strongest_false, people[truth[i - 1]].score);
    }
    std::cout << "weakest true pose " << weakest_true << ", strongest extra pose " << strongest_false << "\n";
    EXPECT_GT(weakest_true, strongest_false);
}

// A standing person's keypoints in a box at (x0, y0), 100 px wide, 300 px tall.
Skeleton2D Standing(double x0, double y0, float score = 0.9f) {
    const double xy[kNumCocoJoints][2] = {{50, 20},  {45, 15},  {55, 15},  {40, 20},  {60, 20},  {30, 60},
                                          {70, 60},  {25, 110}, {75, 110}, {20, 160}, {80, 160}, {40, 160},
                                          {60, 160}, {40, 230}, {60, 230}, {40, 300}, {60, 300}};
    Skeleton2D s;
    for (int j = 0; j < kNumCocoJoints; ++j) {
        s.joints[j].pixel = {x0 + xy[j][0], y0 + xy[j][1]};
        s.joints[j].score = score;
        s.joints[j].valid = true;
    }
    s.score = score;
    return s;
}

TEST(PoseNetDuplicates, PartialAndMirroredCopiesGoNeighboursStay) {
    const Skeleton2D a = Standing(100, 50);
    EXPECT_NEAR(pose::PoseOks(a, a), 1.0, 1e-12);
    Skeleton2D partial = Standing(103, 52, 0.5f);  // 5 upper-body keypoints of the same person
    for (int j = 0; j < kNumCocoJoints; ++j) partial.joints[j].valid = j < 5;
    Skeleton2D mirror = pose::Mirrored(Standing(101, 51, 0.6f));  // left/right exchanged
    EXPECT_LT(pose::PoseOks(a, mirror), 0.5);                     // only the mirror test catches it
    const Skeleton2D neighbour = Standing(230, 50, 0.4f);         // the next person, 30 px apart
    EXPECT_LT(pose::PoseOks(a, neighbour), 0.1);
    const auto kept = pose::SuppressDuplicatePoses({partial, a, mirror, neighbour}, 0.5);
    ASSERT_EQ(kept.size(), 2u);
    EXPECT_EQ(kept[0].score, a.score);
    EXPECT_EQ(kept[1].score, neighbour.score);
    EXPECT_EQ(pose::SuppressDuplicatePoses({partial, a, mirror, neighbour}, 0).size(), 4u);  // off
    EXPECT_EQ(pose::PoseOks(a, Skeleton2D{}), 0.0);
}

TEST(PoseNet, LetterboxKeepsTheAspectAndMapsBack) {
    PERCEPT_REQUIRE_POSENET();
    pose::PoseNetEstimator est;
    const auto p = est.PlacementFor(1920, 1080, 385);
    EXPECT_DOUBLE_EQ(p.scale_x, 385.0 / 1920);
    EXPECT_DOUBLE_EQ(p.scale_y, p.scale_x);
    EXPECT_DOUBLE_EQ(p.pad_x, 0);
    EXPECT_DOUBLE_EQ(p.pad_y, std::floor(0.5 * (385 - 1080 * 385.0 / 1920)));
    // A photo widened to 2:1 with black on the right: letterboxed, its people are found where
    // they are in the photo alone (the input resolution halves, so within a few pixels).
    const ColorImage photo = io::ReadColor(Sample(1));
    ColorImage wide(2 * photo.width(), photo.height(), 3, 0);
    for (int y = 0; y < photo.height(); ++y)
        std::copy(photo.Row(y), photo.Row(y) + 3 * photo.width(), wide.Row(y));
    const auto alone = est.Estimate(photo), widened = est.Estimate(wide);
    ASSERT_EQ(alone.size(), 3u);
    ASSERT_EQ(widened.size(), alone.size());
    for (const auto& a : alone) {
        double best = 1e9;
        for (const auto& w : widened) best = std::min(best, (w[Joint::kNose].pixel - a[Joint::kNose].pixel).norm());
        EXPECT_LT(best, 0.05 * photo.height()) << "a nose moved when the frame was widened";
    }
}

}  // namespace
}  // namespace percept::test
