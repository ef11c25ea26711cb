// The face descriptor network against face-api's own TF.js output
// (tests/reid/fixtures/face-descriptors.json, made by tools/tfjs-reference/face-descriptor.js)
// and against the reference descriptors face-api.js ships for two real faces.
#include "FaceFixtures.hpp"
#include "TestSupport.hpp"

#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/reid/FaceEmbedder.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>

namespace percept::test {
namespace {

namespace fs = std::filesystem;
using reid::FaceEmbedder;
using reid::FaceEmbedding;

constexpr const char* kFaceModel = "face-api/face_recognition_model-weights_manifest.json";

#define PERCEPT_REQUIRE_FACE_MODEL()                                                  \
    if (nn::TryFindModelFile(kFaceModel).empty())                                     \
    GTEST_SKIP() << "face-api's face recognition model not found: run scripts/fetch-models.sh"

FaceEmbedding FromJson(const nlohmann::json& j) {
    FaceEmbedding e{};
    EXPECT_EQ(j.size(), e.size());
    for (std::size_t i = 0; i < e.size() && i < j.size(); ++i) e[i] = j[i].get<float>();
    return e;
}

nlohmann::json Fixture() {
    std::ifstream in(fs::path(PERCEPT_SOURCE_DIR) / "tests/reid/fixtures/face-descriptors.json");
    return nlohmann::json::parse(in);
}

ColorImage Crop(const ColorImage& im, int x0, int y0, int w, int h) {
    ColorImage out(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) out(x, y, c) = im.At(x0 + x, y0 + y, c);
    return out;
}

TEST(FaceEmbedder, MatchesFaceApiInTfjsOnASyntheticChip) {
    PERCEPT_REQUIRE_FACE_MODEL();
    const auto fx = Fixture();
    FaceEmbedder net;
    // 173 x 131: padded to a square and resized, as the library does.
    const FaceEmbedding got = net.Embed(SyntheticFaceInput(fx["synthetic"]["width"], fx["synthetic"]["height"]));
    const float d = reid::EmbeddingDistance(got, FromJson(fx["synthetic"]["descriptor"]));
    std::cout << "L2 to face-api (TF.js) on the synthetic chip: " << d << "\n";
    EXPECT_LT(d, 1e-4f);  // the same pixels: float rounding only (measured ~1e-6)
}

// Real faces: the sample photos' faces as face-api's SSD found them, cropped at the same
// boxes. The photos are decoded by libjpeg here and by jpeg-js in the fixture; the two
// decoders' pixels differ by a grey level or so, which moves the descriptors by 0.01-0.02
// (the network itself agrees to ~1e-6, above).
TEST(FaceEmbedder, MatchesFaceApiInTfjsOnRealFaces) {
    PERCEPT_REQUIRE_FACE_MODEL();
    if (nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / "sample1.jpg").empty())
        GTEST_SKIP() << "sample photos not found: run scripts/fetch-models.sh";
    const auto fx = Fixture();
    ASSERT_GE(fx["faces"].size(), 6u);
    FaceEmbedder net;
    float worst = 0;
    for (const auto& f : fx["faces"]) {
        const ColorImage photo = io::ReadColor(nn::FindModelFile(fs::path(nn::kSamplePhotosDir) / f["photo"].get<std::string>()));
        const auto b = f["box"];
        const FaceEmbedding got = net.Embed(Crop(photo, b[0], b[1], b[2], b[3]));
        const float d = reid::EmbeddingDistance(got, FromJson(f["descriptor"]));
        worst = std::max(worst, d);
        EXPECT_LT(d, 0.03f) << f["photo"] << " box " << b.dump();
    }
    std::cout << "largest L2 to face-api (TF.js) over " << fx["faces"].size() << " real faces: " << worst << "\n";
}

TEST(FaceEmbedder, ReproducesFaceApisReferenceDescriptorsOfTwoRealFaces) {
    PERCEPT_REQUIRE_FACE_MODEL();
    PERCEPT_REQUIRE_DATA(dir, "faces_bbt_dev");
    FaceEmbedder net;
    const std::pair<const char*, const char*> cases[] = {{"images/sheldon/sheldon1.png", "test_data/faceDescriptor1.json"},
                                                         {"images/howard/howard1.png", "test_data/faceDescriptor2.json"}};
    std::vector<FaceEmbedding> got;
    for (const auto& [image, ref] : cases) {
        std::ifstream in(dir / ref);
        const FaceEmbedding want = FromJson(nlohmann::json::parse(in));
        got.push_back(net.Embed(io::ReadColor(dir / image)));  // 150x150 grey chips, read as RGB
        const float d = reid::EmbeddingDistance(got.back(), want);
        std::cout << image << ": L2 to face-api.js's reference " << d << "\n";
        // face-api's own test allows 0.1. Its TF.js CPU run on these PNGs is 0.0355 and 0.0408
        // from the references too (measured): the references come from another backend.
        EXPECT_LT(d, 0.05f) << image;
    }
    EXPECT_GT(reid::EmbeddingDistance(got[0], got[1]), 0.6f);  // two people
}

TEST(FaceEmbedder, PadsToACentredSquareAndNormalizes) {
    // A 150 x 150 chip is not resampled: pixel (x, y) is (v - mean) / 255.
    ColorImage flat(150, 150, 3);
    for (int y = 0; y < 150; ++y)
        for (int x = 0; x < 150; ++x) flat(x, y, 0) = 200, flat(x, y, 1) = 100, flat(x, y, 2) = 0;
    auto in = FaceEmbedder::Preprocess(flat);
    ASSERT_EQ(in.size(), 3u * 150 * 150);
    EXPECT_FLOAT_EQ(in[0], (200 - 122.782f) / 255);
    EXPECT_FLOAT_EQ(in[150 * 150], (100 - 117.001f) / 255);
    EXPECT_FLOAT_EQ(in[2 * 150 * 150 + 150 * 150 - 1], (0 - 104.298f) / 255);
    // 150 x 100 of white: 25 black rows above (the remainder) and 25 below, then no resize.
    ColorImage wide(150, 100, 3);
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 150; ++x)
            for (int c = 0; c < 3; ++c) wide(x, y, c) = 255;
    in = FaceEmbedder::Preprocess(wide);
    EXPECT_FLOAT_EQ(in[24 * 150], (0 - 122.782f) / 255);
    EXPECT_FLOAT_EQ(in[25 * 150], (255 - 122.782f) / 255);
    EXPECT_FLOAT_EQ(in[124 * 150], (255 - 122.782f) / 255);
    EXPECT_FLOAT_EQ(in[125 * 150], (0 - 122.782f) / 255);
    EXPECT_ERROR_CONTAINS(FaceEmbedder::Preprocess(ColorImage(0, 0, 3)), "non-empty RGB");
}

TEST(FaceEmbedder, RefusesAMissingOrTruncatedModel) {
    PERCEPT_REQUIRE_FACE_MODEL();
    TempDir tmp;
    reid::FaceEmbedderConfig c;
    c.model = (tmp / "nothing.json").string();
    EXPECT_ERROR_CONTAINS(FaceEmbedder{c}, "not found");
    const fs::path manifest = nn::FindModelFile(kFaceModel);
    fs::copy_file(manifest, tmp / "m.json");
    c.model = (tmp / "m.json").string();
    EXPECT_ERROR_CONTAINS(FaceEmbedder{c}, "missing");  // no shard beside it
    {
        std::ifstream src(manifest.parent_path() / "face_recognition_model.bin", std::ios::binary);
        std::vector<char> bytes((std::istreambuf_iterator<char>(src)), {});
        std::ofstream(tmp / "face_recognition_model.bin", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    }
    EXPECT_ERROR_CONTAINS(FaceEmbedder{c}, "m.json");  // truncated shard, named by its manifest
    WriteText(tmp / "m.json", "[{\"paths\": [], \"weights\": []}]");
    EXPECT_ERROR_CONTAINS(FaceEmbedder{c}, "conv32_down/conv/filters' is missing");
    WriteText(tmp / "m.json", "{\"not\": \"a list\"");
    EXPECT_ERROR_CONTAINS(FaceEmbedder{c}, "not valid JSON");
}

}  // namespace
}  // namespace percept::test
