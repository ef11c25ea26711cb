// Simulator speed on office-4cam at Kinect v2 resolution (512x424): one camera frame rendered
// (depth, IR, registered color, labels) with the culling renderer and with the naive baseline
// that tests every shape against every pixel, the sensor model alone, and the encoding of a
// frame's files.
#include "percept/io/ImageIo.hpp"
#include "percept/sim/Simulator.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {

using namespace percept;

sim::Simulator& Office() {
    static sim::Simulator s(
        sim::LoadScenario(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/office-4cam.yaml"));
    return s;
}

// A whole camera frame: people posed, rendered over the cached static scene, sensor model,
// ground-truth projections and label images.
void BM_SimFrame(benchmark::State& state) {
    sim::Simulator& s = Office();
    std::int64_t k = 0;
    for (auto _ : state) {
        auto f = s.Render(static_cast<std::size_t>(k % 4), k, 5.0 + 0.033 * static_cast<double>(k % 300));
        benchmark::DoNotOptimize(f.frame.depth.data());
        ++k;
    }
    state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// Rendering only: scene and people into buffers, culling renderer vs naive (every shape against
// every pixel), no static cache in either.
void RenderOnly(benchmark::State& state, bool naive) {
    sim::Simulator& s = Office();
    const auto& scenario = s.scenario();
    const sim::RayTable rays(scenario.cameras[0].sensor.depth);
    std::vector<sim::Drawable> items;
    for (std::size_t i = 0; i < scenario.scene.objects().size(); ++i) {
        sim::Drawable d;
        d.shape = scenario.scene.objects()[i].shape;
        items.push_back(d);
    }
    for (const sim::PersonSpec& p : scenario.people) {
        const sim::BodyState b = sim::Pose(p.shape, sim::Motion(p.script).At(5.0).pose);
        for (const auto& part : b.parts) {
            sim::Drawable d;
            d.shape = part.shape;
            items.push_back(d);
        }
    }
    const Eigen::Isometry3f T = [&] {
        const Isometry3d Td = sim::LookAt(scenario.cameras[0].position, scenario.cameras[0].look_at).inverse();
        Eigen::Isometry3f f = Eigen::Isometry3f::Identity();
        f.linear() = Td.linear().cast<float>();
        f.translation() = Td.translation().cast<float>();
        return f;
    }();
    sim::RenderOptions o;
    o.no_culling = naive;
    sim::RenderBuffers buf;
    for (auto _ : state) {
        buf.Reset(rays.intrinsics().width(), rays.intrinsics().height());
        sim::Render(rays, T, items, buf, o);
        benchmark::DoNotOptimize(buf.z.data());
    }
    state.counters["shapes"] = static_cast<double>(items.size());
}
void BM_RenderCulled(benchmark::State& state) { RenderOnly(state, false); }
void BM_RenderNaiveBaseline(benchmark::State& state) { RenderOnly(state, true); }
BENCHMARK(BM_RenderCulled)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderNaiveBaseline)->Unit(benchmark::kMillisecond)->UseRealTime();

// Encoding one frame's files as the recording writer does (depth, IR PNG; color JPEG; labels).
void BM_EncodeFrame(benchmark::State& state) {
    sim::Simulator& s = Office();
    const auto f = s.Render(0, 0, 5.0);
    const auto dir = std::filesystem::temp_directory_path() / "percept-bench-encode";
    std::filesystem::create_directories(dir);
    for (auto _ : state) {
        io::WriteImage16(dir / "d.png", f.frame.depth);
        io::WriteImage16(dir / "i.png", f.frame.ir);
        io::WriteColor(dir / "c.jpg", f.frame.color);
        io::WriteImage8(dir / "p.png", f.truth.parts);
        io::WriteImage8(dir / "q.png", f.truth.person_ids);
    }
    std::filesystem::remove_all(dir);
}
BENCHMARK(BM_EncodeFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
