// The OpenPose PAF decoder on confidence maps and part affinity fields rendered from known
// skeletons the way OpenPose's training targets are made (Gaussian peaks, unit vectors along
// each limb, averaged where limbs overlap).
#include "TestSupport.hpp"

#include "percept/pose/OpenPose.hpp"

#include <cmath>

namespace percept::test {
namespace {

using Parts = std::vector<Eigen::Vector2d>;  // per model part, map pixels; NaN = absent

struct Maps {
    int w, h;
    std::vector<float> heat, paf;
};

Maps Render(const std::vector<Parts>& people, const pose::OpenPoseLayout& l, int w, int h,
            double sigma = 1.0, double limb_width = 1.0) {
    Maps m{w, h, std::vector<float>(static_cast<std::size_t>(l.HeatmapChannels()) * w * h, 0.f),
           std::vector<float>(static_cast<std::size_t>(l.PafChannels()) * w * h, 0.f)};
    auto at = [&](std::vector<float>& v, int c, int x, int y) -> float& {
        return v[(static_cast<std::size_t>(c) * h + y) * w + x];
    };
    for (const auto& parts : people)
        for (int p = 0; p < l.num_parts; ++p) {
            if (!parts[p].allFinite()) continue;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const double d2 = (Eigen::Vector2d(x, y) - parts[p]).squaredNorm();
                    float& v = at(m.heat, p, x, y);
                    v = std::max(v, static_cast<float>(std::exp(-d2 / (2 * sigma * sigma))));
                }
        }
    std::vector<int> count(static_cast<std::size_t>(w) * h);
    for (std::size_t k = 0; k < l.limbs.size(); ++k) {
        std::fill(count.begin(), count.end(), 0);
        for (const auto& parts : people) {
            const auto a = parts[l.limbs[k][0]], b = parts[l.limbs[k][1]];
            if (!a.allFinite() || !b.allFinite()) continue;
            const Eigen::Vector2d d = b - a;
            const double len = d.norm();
            const Eigen::Vector2d u = d / len;
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const Eigen::Vector2d q = Eigen::Vector2d(x, y) - a;
                    const double along = q.dot(u);
                    const double across = std::abs(q.x() * u.y() - q.y() * u.x());
                    if (along < 0 || along > len || across > limb_width) continue;
                    const int n = ++count[static_cast<std::size_t>(y) * w + x];
                    float& vx = at(m.paf, l.paf[k][0], x, y);
                    float& vy = at(m.paf, l.paf[k][1], x, y);
                    vx = static_cast<float>((vx * (n - 1) + u.x()) / n);
                    vy = static_cast<float>((vy * (n - 1) + u.y()) / n);
                }
        }
    }
    return m;
}

// A standing COCO-18 person with the neck at (x, y), `s` map pixels per unit; arms spread by
// `arm` (positive: outwards).
Parts Person(double x, double y, double s, double arm = 1.0) {
    Parts p(18, Eigen::Vector2d::Constant(std::nan("")));
    p[0] = {x, y - 1.2 * s};                            // nose
    p[1] = {x, y};                                       // neck
    p[2] = {x - 1.0 * s, y};           p[5] = {x + 1.0 * s, y};            // shoulders (r, l)
    p[3] = {x - (1.0 + arm) * s, y + 1.2 * s}; p[6] = {x + (1.0 + arm) * s, y + 1.2 * s};  // elbows
    p[4] = {x - (1.0 + 2 * arm) * s, y + 2.4 * s}; p[7] = {x + (1.0 + 2 * arm) * s, y + 2.4 * s};  // wrists
    p[8] = {x - 0.6 * s, y + 3.0 * s}; p[11] = {x + 0.6 * s, y + 3.0 * s};  // hips
    p[9] = {x - 0.7 * s, y + 4.6 * s}; p[12] = {x + 0.7 * s, y + 4.6 * s};  // knees
    p[10] = {x - 0.8 * s, y + 6.2 * s}; p[13] = {x + 0.8 * s, y + 6.2 * s}; // ankles
    p[14] = {x - 0.3 * s, y - 1.5 * s}; p[15] = {x + 0.3 * s, y - 1.5 * s}; // eyes
    p[16] = {x - 0.6 * s, y - 1.3 * s}; p[17] = {x + 0.6 * s, y - 1.3 * s}; // ears
    return p;
}

// Matches each truth person to a decoded one by the nose and checks every COCO joint.
void ExpectFound(const std::vector<Skeleton2D>& found, const std::vector<Parts>& truth,
                 const pose::OpenPoseLayout& l, double scale, double tol_px) {
    ASSERT_EQ(found.size(), truth.size());
    std::vector<bool> used(found.size(), false);
    for (const auto& t : truth) {
        int best = -1;
        double best_d = 1e9;
        for (std::size_t i = 0; i < found.size(); ++i) {
            const double d = (found[i][Joint::kNose].pixel - ((t[0].array() + 0.5) * scale - 0.5).matrix()).norm();
            if (!used[i] && d < best_d) best = static_cast<int>(i), best_d = d;
        }
        ASSERT_GE(best, 0);
        used[best] = true;
        for (int j = 0; j < kNumCocoJoints; ++j) {
            const auto& part = t[l.coco_part[j]];
            if (!part.allFinite()) continue;
            const Eigen::Vector2d expect = ((part.array() + 0.5) * scale - 0.5).matrix();
            ASSERT_TRUE(found[best].joints[j].valid) << JointName(static_cast<Joint>(j));
            EXPECT_LT((found[best].joints[j].pixel - expect).norm(), tol_px) << JointName(static_cast<Joint>(j));
        }
    }
}

TEST(OpenPoseDecoder, SeparatesThreePeople) {
    const auto& l = pose::Coco18Layout();
    const std::vector<Parts> truth = {Person(15, 12, 4), Person(40, 14, 5), Person(64, 10, 3.5)};
    const Maps m = Render(truth, l, 80, 60);
    const auto found = pose::DecodeOpenPose(m.heat.data(), m.paf.data(), m.w, m.h, l, {}, 8.0, 8.0);
    ExpectFound(found, truth, l, 8.0, 4.0);
}

TEST(OpenPoseDecoder, CrossingArmsStayWithTheirOwners) {
    // Two people side by side whose forearms cross between them.
    const auto& l = pose::Coco18Layout();
    Parts a = Person(25, 15, 5), b = Person(47, 15, 5);
    // a's left arm (shoulder (30, 15)) reaches into b; its forearm crosses b's right upper arm
    // (shoulder (42, 15) to elbow (37, 25)), whose forearm reaches back towards a.
    a[6] = {35, 20};
    a[7] = {44, 26};
    b[3] = {37, 25};
    b[4] = {28, 29};
    const std::vector<Parts> truth = {a, b};
    const Maps m = Render(truth, l, 72, 60);
    const auto found = pose::DecodeOpenPose(m.heat.data(), m.paf.data(), m.w, m.h, l, {}, 8.0, 8.0);
    ExpectFound(found, truth, l, 8.0, 4.0);
}

TEST(OpenPoseDecoder, MissingPartsStayMissingAndWeakPeopleAreDropped) {
    const auto& l = pose::Coco18Layout();
    Parts p = Person(30, 12, 4);
    for (int k : {9, 10, 12, 13}) p[k] = Eigen::Vector2d::Constant(std::nan(""));  // legs hidden
    Parts fragment(18, Eigen::Vector2d::Constant(std::nan("")));
    fragment[2] = {60, 40};  // a lone shoulder-elbow pair: fewer than min_parts
    fragment[3] = {62, 45};
    const Maps m = Render({p, fragment}, l, 80, 60);
    const auto found = pose::DecodeOpenPose(m.heat.data(), m.paf.data(), m.w, m.h, l, {}, 8.0, 8.0);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_FALSE(found[0][Joint::kLeftKnee].valid);
    EXPECT_FALSE(found[0][Joint::kRightAnkle].valid);
    EXPECT_TRUE(found[0][Joint::kLeftHip].valid);
}

TEST(OpenPoseDecoder, Body25LayoutDecodesToo) {
    const auto& l = pose::Body25Layout();
    // BODY_25 = COCO-18 parts renumbered (mid-hip at 8) plus feet; build from the COCO person.
    auto body25 = [](const Parts& c) {
        Parts p(25, Eigen::Vector2d::Constant(std::nan("")));
        const int from_coco[18] = {0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18};
        for (int i = 0; i < 18; ++i) p[from_coco[i]] = c[i];
        p[8] = 0.5 * (c[8] + c[11]);
        return p;
    };
    const std::vector<Parts> truth = {body25(Person(20, 12, 4)), body25(Person(55, 12, 4))};
    const Maps m = Render(truth, l, 80, 60);
    const auto found = pose::DecodeOpenPose(m.heat.data(), m.paf.data(), m.w, m.h, l, {}, 8.0, 8.0);
    ExpectFound(found, truth, l, 8.0, 4.0);
}

TEST(OpenPoseDecoder, EmptyMapsFindNobody) {
    const auto& l = pose::Coco18Layout();
    const Maps m = Render({}, l, 40, 30);
    EXPECT_TRUE(pose::DecodeOpenPose(m.heat.data(), m.paf.data(), m.w, m.h, l, {}).empty());
    EXPECT_ERROR_CONTAINS(pose::LayoutForChannels(44), "44 output channels");
    EXPECT_EQ(pose::LayoutForChannels(57).name, "COCO_18");
    EXPECT_EQ(pose::LayoutForChannels(78).name, "BODY_25");
}

// The layouts against literal copies of OpenPose's own tables (include/openpose/pose/
// poseParametersRender.hpp and poseParameters.cpp, v1.7): POSE_*_PAIRS and POSE_*_MAP_IDX, the
// PAF channel indices relative to the first PAF channel.
TEST(OpenPoseLayouts, MatchOpenPosesPairAndMapIndexLists) {
    auto flat = [](const std::vector<std::array<int, 2>>& v) {
        std::vector<int> f;
        for (const auto& p : v) f.insert(f.end(), {p[0], p[1]});
        return f;
    };
    const std::vector<int> coco_pairs = {1, 2, 1, 5, 2, 3, 3, 4, 5, 6, 6, 7, 1, 8, 8, 9, 9, 10, 1, 11,
                                         11, 12, 12, 13, 1, 0, 0, 14, 14, 16, 0, 15, 15, 17, 2, 16, 5, 17};
    const std::vector<int> coco_map_idx = {12, 13, 20, 21, 14, 15, 16, 17, 22, 23, 24, 25, 0, 1, 2, 3, 4, 5,
                                           6, 7, 8, 9, 10, 11, 28, 29, 30, 31, 34, 35, 32, 33, 36, 37, 18, 19,
                                           26, 27};
    const std::vector<int> body25_pairs = {1, 8, 1, 2, 1, 5, 2, 3, 3, 4, 5, 6, 6, 7, 8, 9, 9, 10, 10, 11,
                                           8, 12, 12, 13, 13, 14, 1, 0, 0, 15, 15, 17, 0, 16, 16, 18, 2, 17,
                                           5, 18, 14, 19, 19, 20, 14, 21, 11, 22, 22, 23, 11, 24};
    const std::vector<int> body25_map_idx = {0, 1, 14, 15, 22, 23, 16, 17, 18, 19, 24, 25, 26, 27, 6, 7, 2, 3,
                                             4, 5, 8, 9, 10, 11, 12, 13, 30, 31, 32, 33, 36, 37, 34, 35, 38, 39,
                                             20, 21, 28, 29, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51};
    EXPECT_EQ(flat(pose::Coco18Layout().limbs), coco_pairs);
    EXPECT_EQ(flat(pose::Coco18Layout().paf), coco_map_idx);
    EXPECT_EQ(flat(pose::Body25Layout().limbs), body25_pairs);
    EXPECT_EQ(flat(pose::Body25Layout().paf), body25_map_idx);
    EXPECT_EQ(pose::Coco18Layout().HeatmapChannels() + pose::Coco18Layout().PafChannels(), 57);
    EXPECT_EQ(pose::Body25Layout().HeatmapChannels() + pose::Body25Layout().PafChannels(), 78);
}

// OpenPose feeds its networks BGR as x / 256 - 0.5; a constant image keeps its values through
// the resize, so each channel is exact.
TEST(OpenPoseInput, IsBgrOverTwoFiftySixMinusAHalfAndKeepsTheAspect) {
    ColorImage rgb(64, 48, 3);
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) {
            rgb(x, y, 0) = 255;  // R
            rgb(x, y, 1) = 128;  // G
            rgb(x, y, 2) = 0;    // B
        }
    const nn::Tensor t = pose::OpenPoseInput(rgb, 96);
    ASSERT_EQ(t.shape, (std::vector<int>{1, 3, 96, 128}));
    const std::size_t plane = 96 * 128;
    EXPECT_NEAR(t.data[0], 0.0f / 256 - 0.5f, 1e-6);             // B first
    EXPECT_NEAR(t.data[plane], 128.0f / 256 - 0.5f, 1e-6);       // G
    EXPECT_NEAR(t.data[2 * plane + 77], 255.0f / 256 - 0.5f, 1e-6);  // R last
    EXPECT_ERROR_CONTAINS(pose::OpenPoseInput(ColorImage{}, 96), "non-empty RGB");
}

TEST(OpenPoseEstimator, MissingModelIsAClearError) {
    pose::OpenPoseConfig c;
    c.model = "/nonexistent/pose_iter_440000.caffemodel";
    EXPECT_ERROR_CONTAINS(pose::OpenPoseEstimator{c}, "not found");
    TempDir dir;
    WriteText(dir / "bad.onnx", "not an onnx model");
    c.model = (dir / "bad.onnx").string();
    EXPECT_ERROR_CONTAINS(pose::OpenPoseEstimator{c}, "OpenCV cannot read OpenPose model");
}

}  // namespace
}  // namespace percept::test
