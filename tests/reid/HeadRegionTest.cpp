// Head regions from the skeleton's head joints and from the person's top point.
#include "percept/reid/HeadRegion.hpp"

#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/pose/MoveNet.hpp"
#include "percept/reid/FaceEmbedder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include <limits>

namespace percept::test {
namespace {

Skeleton2D Head(double cx, double cy, double half_width) {
    Skeleton2D s;
    auto set = [&](Joint j, double x, double y) { s[j] = {Eigen::Vector2d(x, y), 0.9f, true}; };
    set(Joint::kNose, cx, cy);
    set(Joint::kLeftEye, cx + 0.4 * half_width, cy - 0.3 * half_width);
    set(Joint::kRightEye, cx - 0.4 * half_width, cy - 0.3 * half_width);
    set(Joint::kLeftEar, cx + half_width, cy - 0.1 * half_width);
    set(Joint::kRightEar, cx - half_width, cy - 0.1 * half_width);
    return s;
}

bool Inside(const reid::PixelBox& b, double x, double y) {
    return x >= b.x && x <= b.x + b.width && y >= b.y && y <= b.y + b.height;
}

TEST(HeadRegion, FromJointsCoversTheFaceWithRoomAround) {
    const auto r = reid::HeadRegionFromJoints(Head(320, 200, 30), 640, 480);
    ASSERT_TRUE(r);
    // Ear to ear is 60 px: a 132 px square, shifted up a little.
    EXPECT_NEAR(r->width, 132, 2);
    EXPECT_NEAR(r->height, 132, 2);
    for (const auto& [x, y] : {std::pair{290.0, 170.0}, {350.0, 170.0}, {320.0, 240.0}}) EXPECT_TRUE(Inside(*r, x, y));
}

TEST(HeadRegion, FromJointsNeedsTwoConfidentFiniteJointsAndIsClipped) {
    Skeleton2D s = Head(320, 200, 30);
    for (const Joint j : {Joint::kLeftEye, Joint::kRightEye, Joint::kLeftEar}) s[j].valid = false;
    s[Joint::kRightEar].score = 0.1f;
    EXPECT_FALSE(reid::HeadRegionFromJoints(s, 640, 480));
    s[Joint::kRightEar].score = 0.9f;
    s[Joint::kRightEar].pixel.x() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(reid::HeadRegionFromJoints(s, 640, 480));
    const auto edge = reid::HeadRegionFromJoints(Head(5, 5, 30), 640, 480);
    ASSERT_TRUE(edge);
    EXPECT_EQ(edge->x, 0);
    EXPECT_EQ(edge->y, 0);
    EXPECT_FALSE(reid::HeadRegionFromJoints(Head(-500, -500, 30), 640, 480));
    // A tiny face gets the minimum size.
    EXPECT_EQ(reid::HeadRegionFromJoints(Head(320, 200, 2), 640, 480)->width, 24);
}

TEST(HeadRegion, FromTopIsTheMetricSquareProjected) {
    const Intrinsics k(640, 480, 525, 525, 319.5, 239.5);
    const Eigen::Vector3d top(0.0, -0.5, 3.0);  // 3 m away, 0.5 m above the optical axis
    const auto r = reid::HeadRegionFromTop(top, k);
    ASSERT_TRUE(r);
    // 0.2 m at 3 m with f = 525: 35 px.
    EXPECT_NEAR(r->width, 35, 2);
    EXPECT_NEAR(r->height, 35, 2);
    const double top_v = 239.5 + 525 * (-0.5 - 0.03) / 3.0;
    EXPECT_NEAR(r->y, top_v, 1.0);
    EXPECT_TRUE(Inside(*r, 319.5, 239.5 + 525 * (-0.5 + 0.1) / 3.0));  // 10 cm below the top
    EXPECT_FALSE(reid::HeadRegionFromTop(Eigen::Vector3d(0, 0, -1), k));        // behind
    EXPECT_FALSE(reid::HeadRegionFromTop(Eigen::Vector3d(50, 0, 3), k));        // off to the side
    EXPECT_FALSE(reid::HeadRegionFromTop(Eigen::Vector3d(0, std::nan(""), 3), k));
    EXPECT_FALSE(reid::HeadRegionFromTop(top, Intrinsics{}));
}

// On real photos: the faces found in MoveNet's head regions against those found in the whole
// image (the six face-api sample photos, 22 people).
TEST(HeadRegion, MoveNetHeadRegionsFindTheFacesOfTheSamplePhotos) {
    namespace fs = std::filesystem;
    if (nn::TryFindModelFile(nn::kMoveNetModel).empty() ||
        nn::TryFindModelFile("face-api/face_recognition_model-weights_manifest.json").empty() ||
        !fs::exists(reid::FaceFinderConfig{}.landmark_model))
        GTEST_SKIP() << "models not found: run scripts/setup.sh and scripts/fetch-models.sh";
    pose::MoveNetEstimator movenet;
    const reid::FaceFinder finder;
    reid::FaceEmbedder embedder;
    std::size_t whole = 0, in_regions = 0, matched = 0, people = 0;
    for (int i = 1; i <= 6; ++i) {
        const auto photo = nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / ("sample" + std::to_string(i) + ".jpg"));
        if (photo.empty()) GTEST_SKIP() << "sample photos not found: run scripts/fetch-models.sh";
        const ColorImage im = io::ReadColor(photo);
        const auto skeletons = movenet.Estimate(im);
        const auto all = finder.Find(im);
        const auto faces = reid::FindPeopleFaces(im, skeletons, finder, embedder);
        people += skeletons.size();
        whole += all.size();
        in_regions += faces.size();
        for (const auto& f : faces) {
            EXPECT_TRUE(Inside(f.region, f.box.x + f.box.width / 2.0, f.box.y + f.box.height / 2.0));
            double best = 0;
            for (const auto& a : all) best = std::max(best, reid::BoxIou(a.box, f.box));
            matched += best >= 0.5;
        }
    }
    std::cout << "MoveNet people " << people << ", faces in the whole images " << whole << ", in head regions "
              << in_regions << " (" << matched << " of them also found in the whole image)\n";
    // Regression alarm, read off this test's own runs (2026-12-24): with dlib's HOG, 20 faces in
    // the whole images and 18 in the head regions; with SSD (the default, whose region settings
    // were chosen on these photos), 22 and 21. The first-principles check is the line below:
    // a face found in a region is one the whole-image search also finds.
    constexpr std::size_t kRegressionMinInRegions = 21;
    EXPECT_GE(in_regions, kRegressionMinInRegions);
    EXPECT_EQ(matched, in_regions);
}

}  // namespace
}  // namespace percept::test

namespace percept::test {
namespace {

// The fallback region on real faces: for each face of sample3.jpg, a camera that sees it as a
// 0.16 m wide face, and the person's top 3 cm above the face's box; the 0.2 m square above the
// top, projected, contains the face, which the finder finds there again.
TEST(HeadRegion, FromTopFindsTheRealFacesBelowThePersonsTop) {
    namespace fs = std::filesystem;
    const auto photo = nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / "sample3.jpg");
    if (photo.empty() || nn::TryFindModelFile("face-api/face_recognition_model-weights_manifest.json").empty() ||
        !fs::exists(reid::FaceFinderConfig{}.landmark_model))
        GTEST_SKIP() << "models not found: run scripts/setup.sh and scripts/fetch-models.sh";
    const ColorImage im = io::ReadColor(photo);
    const Intrinsics k(im.width(), im.height(), 0.8 * im.width(), 0.8 * im.width(), im.width() / 2.0, im.height() / 2.0);
    const reid::FaceFinder finder;
    reid::FaceEmbedder embedder;
    const auto faces = finder.Find(im);
    ASSERT_EQ(faces.size(), 3u);
    std::vector<std::optional<reid::PixelBox>> regions;
    for (const auto& f : faces) {
        const double z = 0.16 * k.fx() / f.box.width;
        const Eigen::Vector3d top = k.Unproject({f.box.x + 0.5 * f.box.width, f.box.y}, z) - Eigen::Vector3d(0, 0.03, 0);
        regions.push_back(reid::HeadRegionFromTop(top, k));
        ASSERT_TRUE(regions.back());
    }
    regions.push_back(std::nullopt);  // a person without a region: skipped
    const auto found = reid::FindFacesInRegions(im, regions, finder, embedder, reid::kTopRegionFaceFraction);
    ASSERT_EQ(found.size(), 3u);
    for (const auto& p : found) {
        EXPECT_GT(reid::BoxIou(p.box, faces[p.person].box), 0.5) << "face " << p.person;
        // The same face from another box: the same person by a wide margin (half dlib's 0.6).
        EXPECT_LT(reid::EmbeddingDistance(p.descriptor, embedder.Embed(faces[p.person].chip)), 0.3);
    }
}

}  // namespace
}  // namespace percept::test
