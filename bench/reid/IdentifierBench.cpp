// The face identifier's update on one core: one face observed by one of T undecided tracks
// against K known people (10 faces each), the Bayesian (distances, the row update, Sinkhorn over
// the whole T x K table) beside the majority vote (the same distances, no table) as the
// baseline. Target (issue 19): <= 1 ms at 50 tracks x 500 known.
// Run it on one core: taskset -c 0 build/bench/bench_reid_identifier
#include "percept/core/Random.hpp"
#include "percept/reid/FaceIdentifier.hpp"

#include <benchmark/benchmark.h>

namespace {

using namespace percept;

reid::FaceEmbedding RandomFace(Rng& rng) {
    reid::FaceEmbedding f;
    for (auto& v : f) v = static_cast<float>(rng.Gaussian(0, 0.053));
    return f;
}

void Update(benchmark::State& state, reid::IdentifyMethod method) {
    const auto tracks = static_cast<int>(state.range(0)), known = static_cast<int>(state.range(1));
    reid::FaceIdentifierConfig cfg;
    cfg.method = method;
    cfg.accept_probability = 0.999999;  // every track stays undecided: the largest table
    cfg.max_log_ratio = 0.01;
    cfg.vote_faces = 1 << 30;
    reid::FaceIdentifier id(cfg);
    Rng rng(3);
    for (int k = 0; k < known; ++k) {
        std::vector<reid::FaceEmbedding> faces;
        for (int i = 0; i < 10; ++i) faces.push_back(RandomFace(rng));
        id.AddKnown({k + 1, "", faces});
    }
    std::vector<reid::FaceEmbedding> faces;
    for (int i = 0; i < 64; ++i) faces.push_back(RandomFace(rng));
    // Live tracks with 3 faces each; every 8 faces a track they all end and new ones start, so
    // that no track gathers enough evidence to be decided.
    reid::TrackKey base = 0;
    auto restart = [&] {
        for (int t = 0; t < tracks; ++t) id.EndTrack(base + static_cast<reid::TrackKey>(t));
        base += static_cast<reid::TrackKey>(tracks);
        for (int t = 0; t < tracks; ++t)
            for (int i = 0; i < 3; ++i) id.Observe(base + static_cast<reid::TrackKey>(t), RandomFace(rng));
    };
    restart();
    std::size_t n = 0;
    for (auto _ : state) {
        const auto r = id.Observe(base + n % static_cast<std::size_t>(tracks), faces[n % faces.size()]);
        benchmark::DoNotOptimize(r);
        if (++n % (8 * static_cast<std::size_t>(tracks)) == 0) {
            state.PauseTiming();
            restart();
            state.ResumeTiming();
        }
    }
    std::size_t undecided = 0;
    for (int t = 0; t < tracks; ++t)
        undecided += id.Identity(base + static_cast<reid::TrackKey>(t))->state == reid::TrackIdentity::State::kUndecided;
    state.counters["undecided"] = double(undecided);
}

void BM_IdentifierBayesian(benchmark::State& s) { Update(s, reid::IdentifyMethod::kBayesian); }
void BM_IdentifierMajorityVote(benchmark::State& s) { Update(s, reid::IdentifyMethod::kMajorityVote); }

BENCHMARK(BM_IdentifierBayesian)->Args({1, 50})->Args({50, 500})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IdentifierMajorityVote)->Args({1, 50})->Args({50, 500})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
