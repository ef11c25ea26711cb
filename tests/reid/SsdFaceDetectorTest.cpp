// face-api's SSD MobileNet v1 face detector against face-api's own TF.js output
// (tests/reid/fixtures/ssd-faces.json, made by tools/tfjs-reference/face-detector.js).
#include "FaceFixtures.hpp"
#include "TestSupport.hpp"

#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/reid/SsdFaceDetector.hpp"

#include <nlohmann/json.hpp>

#include <fstream>

namespace percept::test {
namespace {

namespace fs = std::filesystem;
using reid::SsdFaceDetector;

constexpr const char* kSsdModel = "face-api/ssd_mobilenetv1_model-weights_manifest.json";

#define PERCEPT_REQUIRE_SSD_MODEL()                                                   \
    if (nn::TryFindModelFile(kSsdModel).empty())                                      \
    GTEST_SKIP() << "face-api's SSD MobileNet v1 model not found: run scripts/fetch-models.sh"

nlohmann::json Fixture() {
    std::ifstream in(fs::path(PERCEPT_SOURCE_DIR) / "tests/reid/fixtures/ssd-faces.json");
    return nlohmann::json::parse(in);
}

TEST(SsdFaceDetector, MatchesFaceApiInTfjsOnEveryAnchorOfASyntheticImage) {
    PERCEPT_REQUIRE_SSD_MODEL();
    const auto fx = Fixture();
    SsdFaceDetector ssd;
    const auto raw = ssd.Forward(SyntheticFaceInput(fx["synthetic"]["width"], fx["synthetic"]["height"]));
    ASSERT_EQ(raw.scores.size(), 5118u);
    double worst_score = 0, worst_box = 0;
    for (const auto& a : fx["synthetic"]["anchors"]) {
        const std::size_t i = a["index"];
        worst_score = std::max(worst_score, std::abs(double(raw.scores[i]) - a["score"].get<double>()));
        for (std::size_t k = 0; k < 4; ++k)
            worst_box = std::max(worst_box, std::abs(double(raw.boxes[i][k]) - a["box"][k].get<double>()));
    }
    EXPECT_LT(worst_score, 1e-4);
    EXPECT_LT(worst_box, 1e-4);  // relative coordinates: 0.05 px at 512
}

// The photos are decoded by jpeg-js there and libjpeg here: the same faces, boxes within a
// pixel or two, scores within 0.02.
TEST(SsdFaceDetector, FindsFaceApisFacesInTheSamplePhotos) {
    PERCEPT_REQUIRE_SSD_MODEL();
    SsdFaceDetector ssd;
    for (const auto& p : Fixture()["photos"]) {
        const fs::path photo = nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / p["photo"].get<std::string>());
        if (photo.empty()) GTEST_SKIP() << "sample photos not found: run scripts/fetch-models.sh";
        const auto got = ssd.Detect(io::ReadColor(photo));
        ASSERT_EQ(got.size(), p["faces"].size()) << photo;
        for (const auto& e : p["faces"]) {
            const reid::PixelBox eb{int(std::lround(e["box"][0].get<double>())), int(std::lround(e["box"][1].get<double>())),
                                    int(std::lround(e["box"][2].get<double>())), int(std::lround(e["box"][3].get<double>()))};
            double best = 0, score = -1;
            for (const auto& g : got)
                if (const double iou = reid::BoxIou(g.Rounded(), eb); iou > best) best = iou, score = g.score;
            EXPECT_GT(best, 0.9) << photo;
            EXPECT_NEAR(score, e["score"].get<double>(), 0.02) << photo;
        }
    }
}

TEST(SsdFaceDetector, RegeneratedAnchorsReproduceTheShippedOnesAndRunAtOtherSizes) {
    PERCEPT_REQUIRE_SSD_MODEL();
    SsdFaceDetector at512;
    const auto& shipped = at512.shipped_anchors();
    ASSERT_EQ(shipped.size(), 5118u);
    const auto again = reid::SsdAnchors(512, shipped);
    ASSERT_EQ(again.size(), shipped.size());
    double worst = 0;
    for (std::size_t i = 0; i < shipped.size(); ++i)
        for (std::size_t k = 0; k < 4; ++k) worst = std::max(worst, double(std::abs(again[i][k] - shipped[i][k])));
    EXPECT_LT(worst, 1e-5);
    // 160: grids 10, 5, 3, 2, 1, 1 -> 300 + 150 + 54 + 24 + 6 + 6 anchors, sized in pixels as at 512
    const auto small = reid::SsdAnchors(160, shipped);
    ASSERT_EQ(small.size(), 540u);
    EXPECT_NEAR((small[0][2] - small[0][0]) * 160, (shipped[0][2] - shipped[0][0]) * 512, 1e-3);
    EXPECT_NEAR(0.5 * (small[3][1] + small[3][3]), 1.5 / 10, 1e-6);  // the second cell's centre
    reid::SsdFaceDetectorConfig c;
    c.input_size = 160;
    EXPECT_EQ(SsdFaceDetector(c).Forward(SyntheticFaceInput(211, 157)).scores.size(), 540u);
    EXPECT_ERROR_CONTAINS(reid::SsdAnchors(160, {}), "5118");
}

TEST(SsdFaceDetector, FindsTheFaceInAHeadRegionAtASmallInput) {
    PERCEPT_REQUIRE_SSD_MODEL();
    const fs::path photo = nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / "sample1.jpg");
    if (photo.empty()) GTEST_SKIP() << "sample photos not found: run scripts/fetch-models.sh";
    const ColorImage im = io::ReadColor(photo);
    SsdFaceDetector big;
    const auto faces = big.Detect(im);
    ASSERT_FALSE(faces.empty());
    reid::SsdFaceDetectorConfig c;
    c.input_size = 128;
    SsdFaceDetector small(c);
    for (const auto& f : faces) {
        // a head region twice the face's size around it
        const reid::PixelBox region{int(f.x - 0.5 * f.width), int(f.y - 0.5 * f.height), int(2 * f.width), int(2 * f.height)};
        const auto in_region = small.Detect(im, region);
        ASSERT_FALSE(in_region.empty());
        EXPECT_GT(reid::BoxIou(in_region.front().Rounded(), f.Rounded()), 0.6);
    }
}

TEST(SsdFaceDetector, RefusesBadModelsAndConfigs) {
    PERCEPT_REQUIRE_SSD_MODEL();
    reid::SsdFaceDetectorConfig c;
    c.input_size = 100;
    EXPECT_ERROR_CONTAINS(SsdFaceDetector{c}, "multiple of 32");
    c = {};
    c.min_confidence = 1.5;
    EXPECT_ERROR_CONTAINS(SsdFaceDetector{c}, "min_confidence");
    c = {};
    TempDir tmp;
    WriteText(tmp / "m.json", "[{\"paths\": [], \"weights\": []}]");
    c.model = (tmp / "m.json").string();
    EXPECT_ERROR_CONTAINS(SsdFaceDetector{c}, "MobilenetV1/Conv2d_0_pointwise/weights' is missing");
    // The face recognition model is a valid manifest of another network.
    c.model = nn::FindModelFile("face-api/face_recognition_model-weights_manifest.json").string();
    EXPECT_ERROR_CONTAINS(SsdFaceDetector{c}, "not face-api's SSD MobileNet v1 face detector model");
    SsdFaceDetector ssd;
    EXPECT_TRUE(ssd.Detect(SyntheticFaceInput(64, 64), reid::PixelBox{-50, -50, 40, 40}).empty());  // outside
    EXPECT_ERROR_CONTAINS(ssd.Detect(ColorImage(32, 32, 1)), "RGB");
}

}  // namespace
}  // namespace percept::test
