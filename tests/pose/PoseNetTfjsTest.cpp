// percept's PoseNet decoder against TF.js PoseNet's own decodeMultiplePoses
// (@tensorflow-models/posenet 2.2.2) on real heads: the PoseNet graph run by TF.js on
// face-api's sample5.jpg (five people). The fixture (heads and TF.js's poses) is made by
// tools/tfjs-reference/posenet-decode.js; it needs no model or photo at test time.
#include "percept/pose/PoseNet.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace percept::test {
namespace {

namespace fs = std::filesystem;
const fs::path kFixtures = fs::path(PERCEPT_SOURCE_DIR) / "tests" / "pose" / "fixtures";

struct Fixture {
    nlohmann::json meta;
    pose::PoseNetOutputs heads;
};

Fixture LoadFixture(const std::string& name) {
    Fixture f;
    std::ifstream js(kFixtures / (name + ".json"));
    f.meta = nlohmann::json::parse(js);
    std::ifstream bin(kFixtures / f.meta.at("heads").get<std::string>(), std::ios::binary);
    nn::Tensor* order[] = {&f.heads.heatmap, &f.heads.offsets, &f.heads.fwd, &f.heads.bwd};
    for (int i = 0; i < 4; ++i) {
        *order[i] = nn::Tensor(f.meta.at("shapes").at(i).get<std::vector<int>>());
        bin.read(reinterpret_cast<char*>(order[i]->data.data()),
                 static_cast<std::streamsize>(order[i]->data.size() * sizeof(float)));
    }
    EXPECT_TRUE(bin.good()) << "truncated heads file";
    EXPECT_EQ(bin.peek(), std::char_traits<char>::eof()) << "heads file longer than its shapes";
    f.heads.output_stride = f.meta.at("output_stride").get<int>();
    return f;
}

TEST(PoseNetTfjs, DecoderMatchesDecodeMultiplePosesOnRealHeads) {
    const Fixture f = LoadFixture("posenet-sample5-385");
    pose::PoseNetConfig cfg;  // the defaults are TF.js PoseNet's
    ASSERT_EQ(cfg.max_poses, f.meta.at("max_poses").get<int>());
    ASSERT_FLOAT_EQ(cfg.part_score_threshold, f.meta.at("part_score_threshold").get<float>());
    ASSERT_FLOAT_EQ(cfg.nms_radius_px, f.meta.at("nms_radius").get<float>());
    ASSERT_EQ(cfg.local_maximum_radius, 1);
    ASSERT_EQ(cfg.refine_steps, 2);

    const auto poses = pose::DecodePoseNet(f.heads, cfg);
    const auto& want = f.meta.at("poses");
    ASSERT_EQ(poses.size(), want.size());
    ASSERT_GE(want.size(), 5u) << "the photo has five people";
    for (std::size_t i = 0; i < poses.size(); ++i) {
        // Same pose, same order (strongest root first), same instance score.
        EXPECT_NEAR(poses[i].score, want[i].at("score").get<double>(), 1e-5) << "pose " << i;
        const auto& kps = want[i].at("keypoints");
        ASSERT_EQ(kps.size(), static_cast<std::size_t>(kNumCocoJoints));
        for (int k = 0; k < kNumCocoJoints; ++k) {
            const auto& kp = kps.at(static_cast<std::size_t>(k));
            const Joint2D& j = poses[i].joints[k];
            EXPECT_NEAR(j.pixel.x(), kp.at(0).get<double>(), 1e-3) << "pose " << i << " keypoint " << k;
            EXPECT_NEAR(j.pixel.y(), kp.at(1).get<double>(), 1e-3) << "pose " << i << " keypoint " << k;
            EXPECT_NEAR(j.score, kp.at(2).get<double>(), 1e-5) << "pose " << i << " keypoint " << k;
        }
    }
}

}  // namespace
}  // namespace percept::test
