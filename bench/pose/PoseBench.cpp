// PoseNet 385x385 and MoveNet MultiPose (384 on the longer side) on OpenCV DNN: forward pass,
// decoding, and end to end (resize, normalize, forward, decode) on a real photo; lifting. The TF.js reference (pure-JS CPU backend) runs in
// the same job from bench/pose/run.sh, which prints both.
#include "percept/io/ImageIo.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/pose/Lifting.hpp"
#include "percept/pose/MoveNet.hpp"
#include "percept/pose/PoseNet.hpp"

#include <benchmark/benchmark.h>

#include <iostream>
#include <memory>
#include <random>

namespace {

using namespace percept;

bool Available(const char* model) {
    return !nn::TryFindModelFile(model).empty() &&
           !nn::TryFindModelFile(std::string(nn::kSamplePhotosDir) + "/sample1.jpg").empty();
}
bool Available() { return Available(nn::kPoseNetModel); }
bool MoveNetAvailable() { return Available(nn::kMoveNetModel); }

const ColorImage& Photo() {
    static const ColorImage img = io::ReadColor(nn::FindModelFile(std::string(nn::kSamplePhotosDir) + "/sample1.jpg"));
    return img;
}

// One estimator per type, made again when the thread count changes.
template <class Estimator, class Config>
Estimator& Cached(int threads) {
    static std::unique_ptr<Estimator> est;
    static int current = -1;
    if (!est || current != threads) {
        Config c;
        c.threads = threads;
        est = std::make_unique<Estimator>(c);
        current = threads;
    }
    return *est;
}
pose::PoseNetEstimator& Estimator(int threads) { return Cached<pose::PoseNetEstimator, pose::PoseNetConfig>(threads); }
pose::MoveNetEstimator& MoveNet(int threads) { return Cached<pose::MoveNetEstimator, pose::MoveNetConfig>(threads); }

void BM_PoseNetForward(benchmark::State& state) {
    if (!Available()) return state.SkipWithError("PoseNet not found: run scripts/fetch-models.sh");
    auto& est = Estimator(static_cast<int>(state.range(0)));
    est.Forward(Photo(), 385);  // warm up
    for (auto _ : state) benchmark::DoNotOptimize(est.Forward(Photo(), 385));
}
BENCHMARK(BM_PoseNetForward)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PoseNetDecode(benchmark::State& state) {
    if (!Available()) return state.SkipWithError("PoseNet not found: run scripts/fetch-models.sh");
    auto& est = Estimator(2);
    const auto heads = est.Forward(Photo(), 385);
    std::size_t people = 0;
    for (auto _ : state) {
        auto p = pose::DecodePoseNet(heads, est.config());
        people = p.size();
        benchmark::DoNotOptimize(p);
    }
    state.counters["poses"] = static_cast<double>(people);
}
BENCHMARK(BM_PoseNetDecode)->Unit(benchmark::kMicrosecond)->UseRealTime();

// Estimate() on the photo, again and again: people found and frames/s.
void EndToEnd(benchmark::State& state, pose::PoseEstimator2D& est) {
    est.Estimate(Photo());  // warm up
    std::size_t people = 0;
    for (auto _ : state) {
        auto p = est.Estimate(Photo());
        people = p.size();
        benchmark::DoNotOptimize(p);
    }
    state.counters["people"] = static_cast<double>(people);
    state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PoseNetEndToEnd(benchmark::State& state) {
    if (!Available()) return state.SkipWithError("PoseNet not found: run scripts/fetch-models.sh");
    EndToEnd(state, Estimator(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_PoseNetEndToEnd)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MoveNetForward(benchmark::State& state) {
    if (!MoveNetAvailable()) return state.SkipWithError("MoveNet not found: run scripts/fetch-models.sh");
    auto& est = MoveNet(static_cast<int>(state.range(0)));
    est.Forward(Photo());  // warm up
    for (auto _ : state) benchmark::DoNotOptimize(est.Forward(Photo()));
}
BENCHMARK(BM_MoveNetForward)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MoveNetDecode(benchmark::State& state) {
    if (!MoveNetAvailable()) return state.SkipWithError("MoveNet not found: run scripts/fetch-models.sh");
    const auto heads = MoveNet(2).Forward(Photo());
    for (auto _ : state) benchmark::DoNotOptimize(pose::DecodeMoveNet(heads));
}
BENCHMARK(BM_MoveNetDecode)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_MoveNetEndToEnd(benchmark::State& state) {
    if (!MoveNetAvailable()) return state.SkipWithError("MoveNet not found: run scripts/fetch-models.sh");
    EndToEnd(state, MoveNet(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_MoveNetEndToEnd)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

// Five people of 17 joints lifted from a noisy 512x424 depth image (the per-frame cost of
// Eqs. 4.2-4.4 with epsilon = 4 px).
void BM_LiftFivePeople(benchmark::State& state) {
    const Intrinsics K(512, 424, 365.5, 365.5, 255.5, 211.5);
    DepthImage depth(512, 424);
    std::mt19937 rng(1);
    std::uniform_int_distribution<int> d(1800, 2200);
    for (std::size_t i = 0; i < depth.size(); ++i) depth.data()[i] = static_cast<std::uint16_t>(d(rng));
    std::vector<Skeleton2D> people(5);
    std::uniform_real_distribution<double> u(10, 400);
    for (auto& p : people)
        for (int j = 0; j < kNumCocoJoints; ++j) p.joints[j] = {Eigen::Vector2d(u(rng), u(rng)), 0.9f, true};
    for (auto _ : state) benchmark::DoNotOptimize(pose::LiftSkeletons(people, depth.View(), K));
}
BENCHMARK(BM_LiftFivePeople)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
