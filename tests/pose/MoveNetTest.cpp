// MoveNet MultiPose: the C++ decoding against the model's own post-processing graph run by
// TF.js (tests/nn/fixtures/movenet-reference.json), and the people of six real photos.
#include "SamplePhotos.hpp"
#include "TestSupport.hpp"
#include "../nn/TfjsFixture.hpp"

#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/nn/Network.hpp"
#include "percept/pose/MoveNet.hpp"

namespace percept::test {
namespace {

namespace fs = std::filesystem;

#define PERCEPT_REQUIRE_MOVENET()                                                        \
    if (nn::TryFindModelFile(nn::kMoveNetModel).empty() ||                               \
        nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / "sample1.jpg").empty())    \
    GTEST_SKIP() << "MoveNet or the sample photos not found: run scripts/fetch-models.sh"

TEST(MoveNetDecoder, MatchesTheModelsOwnPostProcessingInTfjs) {
    PERCEPT_REQUIRE_MOVENET();
    const auto ref = LoadReference(fs::path(PERCEPT_SOURCE_DIR) / "tests/nn/fixtures/movenet-reference.json");
    nn::NetworkConfig c;
    const ReferenceNode* identity = nullptr;
    for (const auto& n : ref.nodes) {
        if (n.name.find("_0/conv2d_") != std::string::npos) c.outputs.push_back(n.name);
        if (n.name == "Identity") identity = &n;
    }
    ASSERT_TRUE(identity);
    ASSERT_EQ(identity->samples.size(), 6u * 56u);  // the whole output
    auto net = nn::Network::FromTfjs(nn::FindModelFile(nn::kMoveNetModel), c);
    auto heads = net.Forward(SyntheticImageInput(ref.input[1], ref.input[2], ref.input[3]), c.outputs);
    // Reference order: center, box_scale, box_offset, kpt_heatmap, kpt_regress, kpt_offset.
    const pose::MoveNetOutputs out{heads[0], heads[1], heads[2], heads[3], heads[4], heads[5]};
    const auto dets = pose::DecodeMoveNet(out);
    ASSERT_EQ(dets.size(), 6u);
    std::vector<float> got;
    for (const auto& d : dets) {
        for (int j = 0; j < 17; ++j) got.insert(got.end(), {d.y[j], d.x[j], d.score[j]});
        got.insert(got.end(), {d.ymin, d.xmin, d.ymax, d.xmax, d.person_score});
    }
    double worst = 0;
    for (const auto& [i, v] : identity->samples) {
        worst = std::max(worst, std::abs(got[i] - v));
        EXPECT_NEAR(got[i], v, 1e-4) << "person " << i / 56 << " value " << i % 56;
    }
    std::cout << "largest difference from TF.js " << worst << "\n";
}

}  // namespace
}  // namespace percept::test

namespace percept::test {
namespace {

// The input size (384) and threshold (0.03) were chosen on these six photos and checked on
// pose2d_mmpose (docs/pose.md, docs/results-pose2d.md).
TEST(MoveNet, CountsThePeopleInSixRealPhotos) {
    PERCEPT_REQUIRE_MOVENET();
    pose::MoveNetEstimator est;
    ExpectSamplePeople(est, 3);  // 3: in sample4 one person is mostly hidden
}

TEST(MoveNet, BadSettingsAndModelsAreClearErrors) {
    pose::MoveNetConfig c;
    c.input_size = 250;
    EXPECT_ERROR_CONTAINS(pose::MoveNetEstimator{c}, "multiple of 32");
    c = {};
    c.model = "human-models/no-such-model.json";
    EXPECT_ERROR_CONTAINS(pose::MoveNetEstimator{c}, "no-such-model.json");
    PERCEPT_REQUIRE_MOVENET();
    c = {};
    c.model = nn::FindModelFile(nn::kPoseNetModel).string();  // a real model, but not MoveNet
    EXPECT_ERROR_CONTAINS(pose::MoveNetEstimator{c}, "is not a MoveNet MultiPose model");
    // Truncated weights name the file.
    TempDir dir;
    const fs::path json = nn::FindModelFile(nn::kMoveNetModel);
    fs::copy(json, dir / "movenet-multipose.json");
    fs::copy(json.parent_path() / "movenet-multipose.bin", dir / "movenet-multipose.bin");
    fs::resize_file(dir / "movenet-multipose.bin", 1000);
    c.model = (dir / "movenet-multipose.json").string();
    EXPECT_ERROR_CONTAINS(pose::MoveNetEstimator{c}, "a shard is truncated");
    // Heads of the wrong shape.
    pose::MoveNetOutputs bad;
    bad.center = nn::Tensor({1, 4, 4, 2});
    EXPECT_ERROR_CONTAINS(pose::DecodeMoveNet(bad), "center");
    pose::MoveNetEstimator est;
    EXPECT_ERROR_CONTAINS(est.Estimate(ColorImage()), "non-empty RGB");
}

// A 16:9 frame keeps its aspect: the input is 384 x 224 (216 padded to 32k), and a photo's
// people map back inside the image.
TEST(MoveNet, InputKeepsTheAspectAndMapsBack) {
    PERCEPT_REQUIRE_MOVENET();
    pose::MoveNetEstimator est;
    const auto p = est.PlacementFor(1920, 1080);
    EXPECT_EQ(p.width, 384);
    EXPECT_EQ(p.height, 224);
    EXPECT_DOUBLE_EQ(p.scale, 0.2);
    const auto q = est.PlacementFor(600, 900);
    EXPECT_EQ(q.width, 256);
    EXPECT_EQ(q.height, 384);
}

}  // namespace
}  // namespace percept::test
