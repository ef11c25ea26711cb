// The person classifier's training with real data: real negatives (sliding boxes, hard-negative
// mining), real positives from a pose estimator (here a fixed one, so no model is needed), the
// held-out real samples, and the equal-error threshold.
#include "TestSupport.hpp"

#include "percept/io/ImageIo.hpp"
#include "percept/train/PersonTraining.hpp"

#include <gtest/gtest.h>

#include <random>

namespace percept::test {
namespace {

TEST(EqualErrorThreshold, HalfwayBetweenSeparatedSetsAndTheCrossingOtherwise) {
    // Apart: any t in (0.2, 0.5] separates them; halfway between the strongest negative and
    // the weakest positive.
    auto [t, rate] = train::EqualErrorThreshold({0.5f, 0.9f}, {-1.f, 0.2f});
    EXPECT_FLOAT_EQ(t, 0.35f);
    EXPECT_DOUBLE_EQ(rate, 0.0);
    // Overlapping: positives 1..4, negatives 0..3. The rates are closest (0.25 apart) for t in
    // (1, 2] (1 of 4 positives missed, 2 of 4 negatives accepted) and in (2, 3] (2 missed, 1
    // accepted): the lower range, halfway down: 1.5, rate (0.25 + 0.5) / 2.
    std::tie(t, rate) = train::EqualErrorThreshold({1, 2, 3, 4}, {0, 1, 2, 3});
    EXPECT_FLOAT_EQ(t, 1.5f);
    EXPECT_DOUBLE_EQ(rate, 0.375);
    // Crossing exactly: positives 2..5, negatives 0..3 with t in (2, 3]: 1 of 4 each.
    std::tie(t, rate) = train::EqualErrorThreshold({2, 3, 4, 5}, {0, 1, 2, 3});
    EXPECT_FLOAT_EQ(t, 2.5f);
    EXPECT_DOUBLE_EQ(rate, 0.25);
    EXPECT_ERROR_CONTAINS(train::EqualErrorThreshold({}, {1.f}), "needs positive and negative");
}

ColorImage Noise(int w, int h, unsigned seed) {
    ColorImage im(w, h, 3);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> u(0, 255);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < 3 * w; ++x) im.Row(y)[x] = static_cast<std::uint8_t>(u(rng));
    return im;
}

Skeleton2D Standing(double x, double eye_y, double ankle_y, float score) {
    Skeleton2D s;
    s.score = score;
    const double shoulder_y = eye_y + 0.2 * (ankle_y - eye_y);
    for (Joint j : {Joint::kLeftEye, Joint::kRightEye}) s[j] = {{x, eye_y}, 1.f, true};
    for (Joint j : {Joint::kLeftShoulder, Joint::kRightShoulder}) s[j] = {{x, shoulder_y}, 1.f, true};
    for (Joint j : {Joint::kLeftHip, Joint::kRightHip}) s[j] = {{x, 0.5 * (eye_y + ankle_y)}, 1.f, true};
    for (Joint j : {Joint::kLeftAnkle, Joint::kRightAnkle}) s[j] = {{x, ankle_y}, 1.f, true};
    return s;
}

TEST(PersonTraining, RealNegativesAndPosesFoundInRealPhotosJoinTheTraining) {
    TempDir dir;
    const auto photo = dir / "photo.png";
    io::WriteColor(photo, Noise(320, 240, 1));
    train::PersonTrainingConfig cfg;
    cfg.scenarios = {std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/office-4cam.yaml"};
    cfg.duration_s = 1;
    cfg.step_s = 1;
    cfg.real_negatives = {photo};
    cfg.real_negatives_per_image = 20;
    cfg.hard_negative_score = -1e9;  // every box is "hard": the mining adds up to the cap
    cfg.hard_negatives_per_image = 7;
    cfg.real_positives = {photo};
    int calls = 0;
    cfg.real_pose = [&](const ColorImage& im) {
        ++calls;
        EXPECT_EQ(im.width(), 320);
        return std::vector<Skeleton2D>{
            Standing(100, 40, 200, 0.9f),  // whole, standing: a positive (and its mirror)
            Standing(250, 40, 200, 0.1f),  // too weak
            Standing(300, 5, 239, 0.9f),   // its head top above the image: cut, not whole
        };
    };
    const auto r = train::TrainPersonClassifier(cfg);
    EXPECT_EQ(calls, 1);
    EXPECT_EQ(r.real_positives, 2u);  // the person and the mirror
    EXPECT_EQ(r.real_positive_frames, 1u);
    EXPECT_EQ(r.real_negatives, 20u);
    EXPECT_EQ(r.hard_negatives, 7u);
    EXPECT_NE(r.classifier->Describe().find("1 real photo or video sources"), std::string::npos)
        << r.classifier->Describe();
    EXPECT_NE(r.classifier->Describe().find("7 of them mined"), std::string::npos);
    // A single photo is never held out: nothing real to calibrate on.
    EXPECT_EQ(r.real_holdout_positives + r.real_holdout_negatives, 0u);

    cfg.real_pose = nullptr;
    EXPECT_ERROR_CONTAINS(train::TrainPersonClassifier(cfg), "need a pose estimator");
    cfg.real_pose = [](const ColorImage&) { return std::vector<Skeleton2D>{}; };
    cfg.real_positives = {dir / "missing"};
    EXPECT_ERROR_CONTAINS(train::TrainPersonClassifier(cfg), "missing");
}

}  // namespace
}  // namespace percept::test
