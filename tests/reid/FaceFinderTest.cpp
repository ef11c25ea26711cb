// dlib's face detector, landmarks and alignment on real photos, and the eval's readers.
#include "TestSupport.hpp"

#include "percept/eval/Faces.hpp"
#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/FaceFinder.hpp"

#include <filesystem>

namespace percept::test {
namespace {

namespace fs = std::filesystem;

#define PERCEPT_REQUIRE_LANDMARKS()                                                        \
    if (!fs::exists(reid::FaceFinderConfig{}.landmark_model))                              \
    GTEST_SKIP() << "dlib's landmark model not found: apt-get install libdlib-data (scripts/setup.sh)"

// faces_bbt_dev's group shot and the faces found in it.
struct GroupShot {
    ColorImage image;
    std::vector<reid::FoundFace> faces;
};
GroupShot FindInGroupShot(const fs::path& dir, const reid::FaceFinder& finder) {
    GroupShot g{io::ReadColor(dir / "images/bbt4.jpg"), {}};
    g.faces = finder.Find(g.image);
    return g;
}

TEST(FaceFinder, FindsTheSixFacesOfTheGroupShotAndAlignsThem) {
    PERCEPT_REQUIRE_LANDMARKS();
    PERCEPT_REQUIRE_DATA(dir, "faces_bbt_dev");
    const reid::FaceFinder finder;
    const auto [im, faces] = FindInGroupShot(dir, finder);
    EXPECT_EQ(faces.size(), 6u);
    for (const auto& e : eval::BbtGroupShotBoxes()) {
        double best = 0;
        for (const auto& f : faces) best = std::max(best, reid::BoxIou(f.box, e));
        EXPECT_GE(best, 0.5) << "expected face at " << e.x << "," << e.y;
    }
    for (const auto& f : faces) {
        EXPECT_EQ(f.chip.width(), reid::kFaceChipSize);
        EXPECT_EQ(f.chip.height(), reid::kFaceChipSize);
        EXPECT_GE(f.score, 0.0);
        // the landmarks lie around the box (the jaw line may leave it a little)
        for (const auto& p : f.landmarks) {
            EXPECT_GT(p.x(), f.box.x - 0.3 * f.box.width);
            EXPECT_LT(p.x(), f.box.x + 1.3 * f.box.width);
        }
    }
    // Searching a region finds only the faces inside it, in the whole image's coordinates.
    const auto left = finder.Find(im, reid::PixelBox{0, 0, 200, im.height()});
    ASSERT_FALSE(left.empty());
    for (const auto& f : left) EXPECT_LE(f.box.x + f.box.width, 200 + 2);
    EXPECT_TRUE(finder.Find(im, reid::PixelBox{-50, -50, 40, 40}).empty());  // outside: nothing, no crash
}

// Three of face-api's sample photos (fetched at setup) whose people all face the camera; the
// other three have faces turned away (docs/results-faces.md).
TEST(FaceFinder, FindsEveryFrontalFaceInThreeSamplePhotos) {
    PERCEPT_REQUIRE_LANDMARKS();
    const std::pair<const char*, std::size_t> photos[] = {{"sample3.jpg", 3}, {"sample5.jpg", 5}, {"sample6.jpg", 4}};
    const reid::FaceFinder finder;
    for (const auto& [name, people] : photos) {
        const fs::path photo = nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / name);
        if (photo.empty()) GTEST_SKIP() << "sample photos not found: run scripts/fetch-models.sh";
        EXPECT_EQ(finder.Find(io::ReadColor(photo)).size(), people) << name;
    }
}

// Turned faces: sample2.jpg has three people, two of them turned well away from the camera.
// SSD finds all three, HOG only the frontal one.
TEST(FaceFinder, SsdFindsTurnedFacesThatHogMisses) {
    PERCEPT_REQUIRE_LANDMARKS();
    const fs::path photo = nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / "sample2.jpg");
    if (photo.empty() || nn::TryFindModelFile(reid::SsdFaceDetectorConfig{}.model).empty())
        GTEST_SKIP() << "sample photos or the SSD model not found: run scripts/fetch-models.sh";
    const ColorImage im = io::ReadColor(photo);
    reid::FaceFinderConfig hog;
    hog.detector = reid::FaceDetectorKind::kHog;
    EXPECT_EQ(reid::FaceFinder().Find(im).size(), 3u);
    EXPECT_EQ(reid::FaceFinder(hog).Find(im).size(), 1u);
}

// No face, a face too small to find, a region of a few pixels: nothing, never a crash, with
// either detector.
TEST(FaceFinder, NoFaceTinyFacesAndTinyRegionsGiveNothing) {
    PERCEPT_REQUIRE_LANDMARKS();
    const fs::path photo = nn::TryFindModelFile(fs::path(nn::kSamplePhotosDir) / "sample3.jpg");
    if (photo.empty() || nn::TryFindModelFile(reid::SsdFaceDetectorConfig{}.model).empty())
        GTEST_SKIP() << "sample photos or the SSD model not found: run scripts/fetch-models.sh";
    const ColorImage im = io::ReadColor(photo);
    // The photo shrunk 24 times: its faces are under 12 px.
    ColorImage small(im.width() / 24, im.height() / 24, 3);
    for (int y = 0; y < small.height(); ++y)
        for (int x = 0; x < small.width(); ++x)
            for (int c = 0; c < 3; ++c) small(x, y, c) = im(24 * x + 12, 24 * y + 12, c);
    ColorImage flat(320, 240, 3);
    for (int y = 0; y < 240; ++y)
        for (int x = 0; x < 320; ++x)
            for (int c = 0; c < 3; ++c) flat(x, y, c) = static_cast<std::uint8_t>((x + 2 * y + 40 * c) % 256);
    for (const auto kind : {reid::FaceDetectorKind::kSsd, reid::FaceDetectorKind::kHog}) {
        reid::FaceFinderConfig c;
        c.detector = kind;
        const reid::FaceFinder finder(c);
        EXPECT_TRUE(finder.Find(small).empty()) << reid::ToString(kind);
        EXPECT_TRUE(finder.Find(flat).empty()) << reid::ToString(kind);
        EXPECT_TRUE(finder.Find(im, reid::PixelBox{100, 100, 6, 6}).empty()) << reid::ToString(kind);
        EXPECT_TRUE(finder.Find(im, reid::PixelBox{100, 100, 0, -5}).empty()) << reid::ToString(kind);
        EXPECT_TRUE(finder.Find(ColorImage(1, 1, 3)).empty()) << reid::ToString(kind);
    }
    reid::FaceFinderConfig bad;
    bad.ssd_region_input_size = 100;
    EXPECT_ERROR_CONTAINS(reid::FaceFinder{bad}, "ssd_region_input_size");
    bad = {};
    bad.hog_region_face_px = 20;
    EXPECT_ERROR_CONTAINS(reid::FaceFinder{bad}, "hog_region_face_px");
    bad = {};
    bad.ssd_region_face_px = 120;  // more than half the 160 input
    EXPECT_ERROR_CONTAINS(reid::FaceFinder{bad}, "ssd_region_face_px");
    EXPECT_ERROR_CONTAINS(reid::FaceFinder().Find(ColorImage(64, 64, 3), reid::PixelBox{0, 0, 32, 32}, 0.0), "face_fraction");
    EXPECT_ERROR_CONTAINS(reid::ParseFaceDetectorKind("cnn"), "ssd or hog");
}

TEST(FaceFinder, ChipFromLandmarksIsTheChipOfTheFind) {
    PERCEPT_REQUIRE_LANDMARKS();
    PERCEPT_REQUIRE_DATA(dir, "faces_bbt_dev");
    const reid::FaceFinder finder;
    const auto [im, faces] = FindInGroupShot(dir, finder);
    ASSERT_FALSE(faces.empty());
    const ColorImage chip = finder.Chip(im, faces[0].landmarks);
    ASSERT_EQ(chip.size(), faces[0].chip.size());
    double diff = 0;
    for (std::size_t i = 0; i < chip.size(); ++i) diff += std::abs(int(chip.data()[i]) - int(faces[0].chip.data()[i]));
    EXPECT_LT(diff / double(chip.size()), 1.0);  // landmarks rounded to whole pixels
}

TEST(FaceFinder, RefusesAMissingOrWrongLandmarkModel) {
    TempDir tmp;
    reid::FaceFinderConfig c;
    c.landmark_model = (tmp / "none.dat").string();
    EXPECT_ERROR_CONTAINS(reid::FaceFinder{c}, "libdlib-data");
    WriteText(tmp / "bad.dat", "not a shape predictor");
    c.landmark_model = (tmp / "bad.dat").string();
    EXPECT_ERROR_CONTAINS(reid::FaceFinder{c}, "not a dlib shape predictor");
    c = {};
    c.upsample = 9;
    EXPECT_ERROR_CONTAINS(reid::FaceFinder{c}, "upsample");
}

// The four people of faces_bbt_dev: all 20 crops cluster into their 4 identities.
TEST(FaceIdentities, TheRealCropsClusterIntoTheirFourPeople) {
    PERCEPT_REQUIRE_LANDMARKS();
    PERCEPT_REQUIRE_DATA(dir, "faces_bbt_dev");
    if (nn::TryFindModelFile("face-api/face_recognition_model-weights_manifest.json").empty())
        GTEST_SKIP() << "face-api's face recognition model not found: run scripts/fetch-models.sh";
    reid::FaceEmbedder embedder;
    const reid::FaceFinder finder;
    const auto s = eval::ScoreFaceIdentities(dir / "images", embedder, &finder);
    EXPECT_EQ(s.identities, 4u);
    EXPECT_EQ(s.crops, 20u);
    EXPECT_EQ(s.clusters, 4u);
    EXPECT_DOUBLE_EQ(s.cluster_purity, 1.0);
    EXPECT_GT(s.auc, 0.99);
    EXPECT_LT(s.same.mean, 0.6);
    EXPECT_GT(s.different.mean, 0.6);
}

TEST(FaceIdentities, ClustersAreComponentsOfCloseDescriptors) {
    auto at = [](float v) {
        reid::FaceEmbedding e{};
        e[0] = v;
        return e;
    };
    const auto labels = eval::ClusterFaces({at(0), at(0.1f), at(2), at(2.2f), at(5)}, 0.6);
    ASSERT_EQ(labels.size(), 5u);
    EXPECT_EQ(labels[0], labels[1]);
    EXPECT_EQ(labels[2], labels[3]);
    EXPECT_NE(labels[0], labels[2]);
    EXPECT_NE(labels[4], labels[0]);
    EXPECT_NE(labels[4], labels[2]);
    EXPECT_TRUE(eval::ClusterFaces({}, 0.6).empty());
}

TEST(ImglabXml, ReadsBoxesAndPartsAndRefusesMalformedFiles) {
    TempDir tmp;
    std::string parts;
    for (int k = 0; k < 68; ++k) parts += "<part name='" + std::to_string(k) + "' x='" + std::to_string(10 + k) + "' y='20'/>\n";
    WriteText(tmp / "ok.xml", "<dataset><images>\n<image file='a.jpg' width='9' height='9'>\n"
                              "<box top='5' left='6' width='30' height='31'>\n" + parts +
                              "</box>\n<box top='1' left='2' width='3' height='4'/>\n</image>\n</images></dataset>\n");
    const auto f = eval::ReadImglabXml(tmp / "ok.xml");
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].image, tmp / "a.jpg");
    ASSERT_EQ(f[0].boxes.size(), 2u);
    EXPECT_EQ(f[0].boxes[0].x, 6);
    EXPECT_EQ(f[0].boxes[0].y, 5);
    EXPECT_EQ(f[0].boxes[0].width, 30);
    EXPECT_EQ(f[0].landmarks[0].size(), 68u);
    EXPECT_TRUE(f[0].landmarks[1].empty());
    WriteText(tmp / "orphan.xml", "<box top='5' left='6' width='30' height='31'>\n");
    EXPECT_ERROR_CONTAINS(eval::ReadImglabXml(tmp / "orphan.xml"), "orphan.xml:1: a box before any image");
    WriteText(tmp / "escape.xml", "<image file='../../etc/passwd'>\n");
    EXPECT_ERROR_CONTAINS(eval::ReadImglabXml(tmp / "escape.xml"), "not beside the file");
    WriteText(tmp / "short.xml", "<image file='a.jpg'>\n<box top='5' left='6' width='30' height='31'>\n<part name='00' x='1' y='2'/>\n");
    EXPECT_ERROR_CONTAINS(eval::ReadImglabXml(tmp / "short.xml"), "has 1 parts, not 68");
    EXPECT_ERROR_CONTAINS(eval::ReadImglabXml(tmp / "missing.xml"), "cannot read");
}

}  // namespace
}  // namespace percept::test
