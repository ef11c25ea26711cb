// Depth to point cloud at 512x424 (Kinect v2, IR-colored) and 640x480 (Kinect v1, RGB), side by
// side: percept on one thread and on all cores, the straightforward baseline (a per-pixel loop
// filling a pcl::PointCloud<PointXYZRGB> with push_back), OpenCV's cv::rgbd::depthTo3d, and a
// memcpy of the output's size (the memory-bandwidth floor).
#include "percept/cloud/CloudGenerator.hpp"
#include "percept/sim/Simulator.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/rgbd.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstring>
#include <filesystem>

namespace {

using namespace percept;

struct Input {
    Frame frame;
    bool ir = false;  // IR-colored (Kinect v2) or RGB (Kinect v1)
};

const Input& Get(int size) {
    static Input k2, k1;
    static bool ready = false;
    if (!ready) {
        const auto dir = std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios";
        sim::Simulator office(sim::LoadScenario(dir / "office-4cam.yaml"));
        k2.frame = office.Render(0, 0, 5.0).frame;
        k2.ir = true;
        sim::Simulator kinect1(sim::LoadScenario(dir / "single-person-2kinect1.yaml"));
        k1.frame = kinect1.Render(0, 0, 3.0).frame;
        ready = true;
    }
    return size == 512 ? k2 : k1;
}

void Label(benchmark::State& state, const Input& in) {
    const auto n = static_cast<double>(in.frame.depth.size());
    state.counters["Mpoints/s"] = benchmark::Counter(n * state.iterations() / 1e6, benchmark::Counter::kIsRate);
    state.SetLabel(fmt::format("{}x{} {}", in.frame.depth.width(), in.frame.depth.height(), in.ir ? "IR" : "RGB"));
}

void BM_Percept(benchmark::State& state) {
    const Input& in = Get(static_cast<int>(state.range(0)));
    cloud::CloudConfig cfg;
    cfg.threads = static_cast<int>(state.range(1));
    cfg.color = in.ir ? cloud::CloudColor::kIr : cloud::CloudColor::kRgb;
    cloud::CloudGenerator gen(*in.frame.camera->depth, cfg);
    PointCloud out;
    for (auto _ : state) {
        gen.Process(in.frame.depth, &in.frame.ir, &in.frame.color, out);
        benchmark::DoNotOptimize(out.z().data());
    }
    Label(state, in);
}
BENCHMARK(BM_Percept)->ArgNames({"size", "threads"})->Args({512, 1})->Args({512, 0})->Args({640, 1})->Args({640, 0})
    ->Unit(benchmark::kMicrosecond)->UseRealTime();

// Geometry only (x, y, z), no color: what cv::rgbd::depthTo3d computes.
void BM_PerceptXyzOnly(benchmark::State& state) {
    const Input& in = Get(static_cast<int>(state.range(0)));
    cloud::CloudConfig cfg;
    cfg.threads = 1;
    cloud::CloudGenerator gen(*in.frame.camera->depth, cfg);
    PointCloud out;
    for (auto _ : state) {
        gen.Process(in.frame.depth, nullptr, nullptr, out);
        benchmark::DoNotOptimize(out.z().data());
    }
    Label(state, in);
}
BENCHMARK(BM_PerceptXyzOnly)->ArgNames({"size"})->Arg(512)->Arg(640)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_PclPushBackBaseline(benchmark::State& state) {
    const Input& in = Get(static_cast<int>(state.range(0)));
    const Intrinsics& k = *in.frame.camera->depth;
    const int w = k.width(), h = k.height();
    for (auto _ : state) {
        pcl::PointCloud<pcl::PointXYZRGB>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZRGB>);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                pcl::PointXYZRGB p;
                const float d = in.frame.depth(x, y) * 0.001f;
                if (d == 0) {
                    p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
                } else {
                    p.z = d;
                    p.x = (x - k.cx()) * d / k.fx();
                    p.y = (y - k.cy()) * d / k.fy();
                }
                if (in.ir) {
                    const auto v = static_cast<std::uint8_t>(std::min(255, in.frame.ir(x, y) / 16));
                    p.r = p.g = p.b = v;
                } else {
                    p.r = in.frame.color(x, y, 0);
                    p.g = in.frame.color(x, y, 1);
                    p.b = in.frame.color(x, y, 2);
                }
                cloud->push_back(p);
            }
        }
        cloud->width = w;
        cloud->height = h;
        benchmark::DoNotOptimize(cloud->points.data());
    }
    Label(state, in);
}
BENCHMARK(BM_PclPushBackBaseline)->ArgNames({"size"})->Arg(512)->Arg(640)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_OpenCvDepthTo3d(benchmark::State& state) {
    const Input& in = Get(static_cast<int>(state.range(0)));
    const Intrinsics& k = *in.frame.camera->depth;
    const cv::Mat K = (cv::Mat_<float>(3, 3) << k.fx(), 0, k.cx(), 0, k.fy(), k.cy(), 0, 0, 1);
    const cv::Mat depth(k.height(), k.width(), CV_16UC1, const_cast<std::uint16_t*>(in.frame.depth.data()));
    cv::Mat points;
    for (auto _ : state) {
        cv::rgbd::depthTo3d(depth, K, points);
        benchmark::DoNotOptimize(points.data);
    }
    Label(state, in);
}
BENCHMARK(BM_OpenCvDepthTo3d)->ArgNames({"size"})->Arg(512)->Arg(640)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The floor: copying as many bytes as the cloud holds (x, y, z floats + 3 color bytes a point).
void BM_MemcpyFloor(benchmark::State& state) {
    const Input& in = Get(static_cast<int>(state.range(0)));
    const std::size_t bytes = in.frame.depth.size() * (3 * sizeof(float) + 3);
    std::vector<char> src(bytes, 1), dst(bytes);
    for (auto _ : state) {
        std::memcpy(dst.data(), src.data(), bytes);
        benchmark::DoNotOptimize(dst.data());
        benchmark::ClobberMemory();
    }
    Label(state, in);
}
BENCHMARK(BM_MemcpyFloor)->ArgNames({"size"})->Arg(512)->Arg(640)->Unit(benchmark::kMicrosecond)->UseRealTime();


void BM_PerceptCuda(benchmark::State& state) {
    if (!cloud::CudaAvailable()) {
        state.SkipWithError(("CUDA: " + cloud::CudaStatus()).c_str());
        return;
    }
    const Input& in = Get(static_cast<int>(state.range(0)));
    cloud::CloudConfig cfg;
    cfg.device = cloud::Device::kCuda;
    cfg.color = in.ir ? cloud::CloudColor::kIr : cloud::CloudColor::kRgb;
    cloud::CloudGenerator gen(*in.frame.camera->depth, cfg);
    PointCloud out;
    for (auto _ : state) {
        gen.Process(in.frame.depth, &in.frame.ir, &in.frame.color, out);  // transfers included
        benchmark::DoNotOptimize(out.z().data());
    }
    Label(state, in);
}
BENCHMARK(BM_PerceptCuda)->ArgNames({"size"})->Arg(512)->Arg(640)->Unit(benchmark::kMicrosecond)->UseRealTime();


}  // namespace

BENCHMARK_MAIN();
