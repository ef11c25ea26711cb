// Face stages on one core: the 128-D descriptor of one chip and of a batch of 4, and the face
// finder (dlib HOG, 68 landmarks, alignment) on a head-sized crop (1.5x the face box) without
// and with doubling the image first (the default). Uses sample3.jpg of the fetched models
// (scripts/fetch-models.sh). Run it on one core: taskset -c 0 build/bench/bench_reid
#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/reid/FaceEmbedder.hpp"
#include "percept/reid/FaceFinder.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include <filesystem>
#include <optional>

namespace {

using namespace percept;

// The first face of sample3.jpg, and a square crop 1.5x its box around it (a head region).
struct Inputs {
    ColorImage crop, chip;
};
const std::optional<Inputs>& Load() {
    static const std::optional<Inputs> inputs = []() -> std::optional<Inputs> {
        const auto photo = nn::TryFindModelFile(std::filesystem::path(nn::kSamplePhotosDir) / "sample3.jpg");
        if (photo.empty()) return std::nullopt;
        const ColorImage im = io::ReadColor(photo);
        const reid::FaceFinder finder;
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
        return Inputs{crop, faces.front().chip};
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

void BM_FaceFinderOnHeadCrop(benchmark::State& state) {
    const auto& in = Load();
    if (!in) return state.SkipWithError("sample photos or models missing: run scripts/fetch-models.sh");
    reid::FaceFinderConfig c;
    c.upsample = static_cast<int>(state.range(0));
    const reid::FaceFinder finder(c);
    std::size_t found = 0;
    for (auto _ : state) found = finder.Find(in->crop).size();
    state.counters["faces"] = double(found);
    state.counters["crop_px"] = in->crop.width();
}
BENCHMARK(BM_FaceFinderOnHeadCrop)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
