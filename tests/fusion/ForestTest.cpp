// The body-part forest: it learns a small problem exactly, saves and loads identically, and
// names what is wrong with a bad file.
#include "TestSupport.hpp"

#include "percept/fusion/BodyPartForest.hpp"
#include "percept/fusion/BodyParts.hpp"

#include <fstream>
#include <iterator>

namespace percept::fusion {
namespace {

constexpr float kF = 500.0f;  // focal length of the synthetic images (pixels)

// A 0.4 m square at `depth_m` in a 200x200 image, alone (label 1) or in front of a wall 0.5 m
// behind it that fills the image (label 2). Depth-difference features that reach past the square
// tell them apart: the far background (10 m) against the wall.
DepthCrop Square(bool on_wall, float depth_m, int shift_px) {
    DepthCrop c;
    c.fx = c.fy = kF;
    c.depth = DepthImageF(200, 200, 1, on_wall ? depth_m + 0.5f : 10.0f);
    c.labels = LabelImage(200, 200, 1, 0);
    const int half = static_cast<int>(0.2f * kF / depth_m);
    for (int y = 100 - half; y < 100 + half; ++y)
        for (int x = 100 - half + shift_px; x < 100 + half + shift_px; ++x) {
            c.depth(x, y) = depth_m;
            c.labels(x, y) = on_wall ? 2 : 1;
        }
    // The wall is foreground too but unlabelled (0): it is never sampled for training.
    return c;
}

std::vector<DepthCrop> SquareSet(int n, int seed) {
    std::vector<DepthCrop> set;
    for (int i = 0; i < n; ++i)
        set.push_back(Square((i + seed) % 2 == 1, 2.0f + 0.25f * static_cast<float>((i * 7 + seed) % 5),
                             ((i * 13 + seed) % 11) - 5));
    return set;
}

double Accuracy(const BodyPartForest& forest, const std::vector<DepthCrop>& set) {
    std::size_t n = 0, right = 0;
    LabelImage out;
    for (const auto& im : set) {
        forest.Classify(im.depth, im.fx, im.fy, out);
        for (std::size_t i = 0; i < im.labels.size(); ++i) {
            if (im.labels.data()[i] == 0) continue;
            ++n;
            right += out.data()[i] == im.labels.data()[i];
        }
    }
    return n ? double(right) / double(n) : 0.0;
}

ForestTrainingConfig SmallConfig() {
    ForestTrainingConfig c;
    c.trees = 2;
    c.max_depth = 8;
    c.candidates = 60;
    c.node_samples = 2000;
    c.min_leaf = 2;
    c.pixels_per_image = 300;
    c.threads = 1;
    return c;
}

TEST(BodyPartForest, LearnsASmallSyntheticProblemExactly) {
    const auto train = SquareSet(12, 0);
    ForestTrainingStats st;
    const BodyPartForest forest = BodyPartForest::Train(train, SmallConfig(), &st);
    EXPECT_EQ(forest.trees(), 2);
    EXPECT_GT(st.pixels, 1000u);
    EXPECT_DOUBLE_EQ(Accuracy(forest, train), 1.0);
    EXPECT_GT(Accuracy(forest, SquareSet(10, 3)), 0.99);  // unseen shifts: a few edge pixels may go wrong
}

TEST(BodyPartForest, ASavedForestLoadsIdentically) {
    const BodyPartForest forest = BodyPartForest::Train(SquareSet(8, 1), SmallConfig());
    test::TempDir dir;
    forest.Save(dir / "f.bpf");
    const BodyPartForest back = BodyPartForest::Load(dir / "f.bpf");
    ASSERT_EQ(back.trees(), forest.trees());
    EXPECT_EQ(back.far_m(), forest.far_m());
    for (int t = 0; t < forest.trees(); ++t) {
        const auto& a = forest.tree_data()[static_cast<std::size_t>(t)];
        const auto& b = back.tree_data()[static_cast<std::size_t>(t)];
        ASSERT_EQ(a.nodes.size(), b.nodes.size());
        EXPECT_EQ(a.leaves, b.leaves);
        for (std::size_t i = 0; i < a.nodes.size(); ++i) {
            EXPECT_EQ(a.nodes[i].threshold, b.nodes[i].threshold);
            EXPECT_EQ(a.nodes[i].left, b.nodes[i].left);
            EXPECT_EQ(a.nodes[i].ux, b.nodes[i].ux);
        }
    }
    back.Save(dir / "g.bpf");
    EXPECT_EQ(test::ReadText(dir / "f.bpf"), test::ReadText(dir / "g.bpf"));
    const DepthCrop im = Square(true, 2.3f, 2);
    LabelImage la, lb;
    forest.Classify(im.depth, im.fx, im.fy, la);
    back.Classify(im.depth, im.fx, im.fy, lb);
    EXPECT_EQ(la, lb);
}

TEST(BodyPartForest, BadFilesGiveNamedErrors) {
    const BodyPartForest forest = BodyPartForest::Train(SquareSet(6, 2), SmallConfig());
    test::TempDir dir;
    forest.Save(dir / "good.bpf");
    const std::string good = test::ReadText(dir / "good.bpf");
    const auto write = [&](const std::string& name, const std::string& bytes) {
        std::ofstream(dir / name, std::ios::binary) << bytes;
        return dir / name;
    };
    EXPECT_ERROR_CONTAINS(BodyPartForest::Load(dir / "missing.bpf"), "no such body-part forest file");
    EXPECT_ERROR_CONTAINS(BodyPartForest::Load(dir.path()), "not a regular file");
    EXPECT_ERROR_CONTAINS(BodyPartForest::Load(write("text.bpf", "hello, world")), "not a percept body-part forest");
    EXPECT_ERROR_CONTAINS(BodyPartForest::Load(write("cut.bpf", good.substr(0, good.size() / 2))), "truncated");
    std::string v2 = good;
    v2[8] = 2;  // the version
    EXPECT_ERROR_CONTAINS(BodyPartForest::Load(write("v2.bpf", v2)), "version 2");
    std::string flipped = good;
    flipped[flipped.size() - 20] ^= 0x5a;  // a leaf byte
    EXPECT_ERROR_CONTAINS(BodyPartForest::Load(write("flip.bpf", flipped)), "checksum mismatch");
    EXPECT_ERROR_CONTAINS(BodyPartForest::Load(write("extra.bpf", good + "x")), "after the forest's checksum");
}

TEST(BodyPartForest, RefusesTrainingWithoutLabelledPixels) {
    DepthCrop empty;
    empty.fx = empty.fy = kF;
    empty.depth = DepthImageF(20, 20, 1, 10.0f);
    empty.labels = LabelImage(20, 20, 1, 0);
    const std::vector<DepthCrop> set{empty};
    EXPECT_ERROR_CONTAINS(BodyPartForest::Train(set, SmallConfig()), "no labelled foreground pixel");
    ForestTrainingConfig bad = SmallConfig();
    bad.trees = 0;
    EXPECT_ERROR_CONTAINS(BodyPartForest::Train(SquareSet(2, 0), bad), "trees must be");
}

TEST(BodyPartForest, NanAndZeroDepthAreBackground) {
    const BodyPartForest forest = BodyPartForest::Train(SquareSet(8, 0), SmallConfig());
    DepthImageF d(50, 50, 1, std::numeric_limits<float>::quiet_NaN());
    d(10, 10) = 0.0f;
    d(11, 10) = -1.0f;
    LabelImage out;
    forest.Classify(d, kF, kF, out);
    for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out.data()[i], 0);
}

TEST(BodyParts, NamesAndMirrorsMatchTheSimulatorsLabels) {
    // Literal pairs: the body model's left/right parts (sim/Body.hpp numbering).
    const std::pair<int, int> pairs[] = {{1, 2}, {4, 5}, {6, 7}, {8, 9}, {10, 11}, {12, 13}, {14, 15}, {16, 17},
                                         {18, 19}, {20, 21}, {22, 23}};
    for (auto [l, r] : pairs) {
        EXPECT_EQ(MirrorPart(l), r);
        EXPECT_EQ(MirrorPart(r), l);
    }
    EXPECT_EQ(MirrorPart(3), 3);
    EXPECT_EQ(MirrorPart(0), 0);
    EXPECT_EQ(PartName(1), "head_left");
    EXPECT_EQ(PartName(23), "foot_right");
}

}  // namespace
}  // namespace percept::fusion
