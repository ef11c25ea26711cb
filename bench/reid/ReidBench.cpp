// Face stages on one core: the 128-D descriptor of one chip and of a batch of 4; the face
// finder (detection, 68 landmarks, alignment) in a head-sized region (1.5x the face box) with
// dlib's HOG and with face-api's SSD (the default); the SSD network alone on that crop at three
// input sizes. Uses sample3.jpg of the fetched models
// (scripts/fetch-models.sh). Run it on one core: taskset -c 0 build/bench/bench_reid
#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/FaceFinder.hpp"
#include "percept/reid/SsdFaceDetector.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <filesystem>
#include <optional>

namespace {

using namespace percept;

// The first face of sample3.jpg, and a square 1.5x its box around it (a head region), as a
// crop and as a region of the photo.
struct Inputs {
    ColorImage photo, crop, chip;
    reid::PixelBox region;
};
const std::optional<Inputs>& Load() {
    static const std::optional<Inputs> inputs = []() -> std::optional<Inputs> {
        const auto photo = nn::TryFindModelFile(std::filesystem::path(nn::kSamplePhotosDir) / "sample3.jpg");
        if (photo.empty()) return std::nullopt;
        const ColorImage im = io::ReadColor(photo);
        reid::FaceFinderConfig hog;
        hog.detector = reid::FaceDetectorKind::kHog;
        const reid::FaceFinder finder(hog);
        const auto faces = finder.Find(im);
        if (faces.empty()) return std::nullopt;
        const auto& b = faces.front().box;
        const int side = std::max(b.width, b.height) * 3 / 2;
        const int x0 = std::clamp(b.x + b.width / 2 - side / 2, 0, im.width() - side);
        const int y0 = std::clamp(b.y + b.height / 2 - side / 2, 0, im.height() - side);
        ColorImage crop(side, side, 3);
        for (int y = 0; y < side; ++y)
            for (int x = 0; x < side; ++x)
                for (int c = 0; c < 3; ++c) crop(x, y, c) = im(x0 + x, y0 + y, c);
        return Inputs{im, crop, faces.front().chip, {x0, y0, side, side}};
    }();
    return inputs;
}

void BM_FaceDescriptor(benchmark::State& state) {
    cv::setNumThreads(1);
    const auto& in = Load();
    if (!in) return state.SkipWithError("sample photos or models missing: run scripts/fetch-models.sh");
    reid::FaceEmbedder net;
    const std::vector<const ColorImage*> chips(static_cast<std::size_t>(state.range(0)), &in->chip);
    for (auto _ : state) benchmark::DoNotOptimize(net.Embed(chips));
    state.SetItemsProcessed(state.iterations() * state.range(0));  // faces per second
}
BENCHMARK(BM_FaceDescriptor)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

// The face finder (detection, 68 landmarks, alignment) in the head region of the photo: 0,
// dlib's HOG on the region resized so that its face is 90 px (its default); 1, HOG on the region
// doubled, as a whole image is searched; 2, face-api's SSD (the finder's default: a window in
// which the face is 40 px of a 160 input).
void BM_FaceFinderInHeadRegion(benchmark::State& state) {
    cv::setNumThreads(1);
    const auto& in = Load();
    if (!in) return state.SkipWithError("sample photos or models missing: run scripts/fetch-models.sh");
    reid::FaceFinderConfig c;
    c.detector = state.range(0) == 2 ? reid::FaceDetectorKind::kSsd : reid::FaceDetectorKind::kHog;
    if (state.range(0) == 1) c.hog_region_face_px = 0, c.upsample = 1;
    const reid::FaceFinder finder(c);
    std::size_t found = 0;
    for (auto _ : state) found = finder.Find(in->photo, in->region).size();
    state.counters["faces"] = double(found);
    state.counters["region_px"] = in->region.width;
}
BENCHMARK(BM_FaceFinderInHeadRegion)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// face-api's SSD MobileNet v1 on the same head crop, at the network input size given.
void BM_SsdFaceDetector(benchmark::State& state) {
    cv::setNumThreads(1);
    const auto& in = Load();
    if (!in) return state.SkipWithError("sample photos or models missing: run scripts/fetch-models.sh");
    reid::SsdFaceDetectorConfig c;
    c.input_size = static_cast<int>(state.range(0));
    reid::SsdFaceDetector ssd(c);
    std::size_t found = 0;
    for (auto _ : state) found = ssd.Detect(in->crop).size();
    state.counters["faces"] = double(found);
}
BENCHMARK(BM_SsdFaceDetector)->Arg(512)->Arg(256)->Arg(128)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
