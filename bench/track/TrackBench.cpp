// The master's cost: one incoming skeleton set (every person one camera sees) through the
// multi-view skeleton tracker (transform, Mahalanobis costs, Hungarian, one UKF update per
// joint), for 1..40 people and 1..8 cameras; beside it, its floors in the same run: one joint's
// UKF predict+update, the Hungarian assignment alone, and the MAF-only tracker (the same
// association, no UKF). And the camera node: a rendered Kinect v2 frame to lifted skeletons
// with the oracle and, when the model is fetched, with PoseNet.
#include "percept/nn/ModelPath.hpp"
#include "percept/pipeline/CameraNode.hpp"
#include "percept/sim/Simulator.hpp"
#include "percept/track/AlphaBetaFilter.hpp"
#include "percept/track/KalmanFilter.hpp"
#include "percept/track/MovingAverageFilter.hpp"
#include "percept/track/UnscentedKalmanFilter.hpp"
#include "percept/track/Hungarian.hpp"
#include "percept/track/SkeletonTracker.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>

namespace {

using namespace percept;

// People on a grid 1.2 m apart, walking slowly; camera c sees everyone in its frame.
struct Crowd {
    int people, cameras;
    std::vector<Isometry3d> T_world_cam;
    std::mt19937 rng{3};

    Crowd(int n, int c) : people(n), cameras(c) {
        for (int i = 0; i < c; ++i) {
            Isometry3d T = Isometry3d::Identity();
            T.translation() = Eigen::Vector3d(0.1 * i, -0.05 * i, 0);
            T_world_cam.push_back(T);
        }
    }
    NodeOutput Input(Stamp t, int camera) {
        std::normal_distribution<double> noise(0, 0.02);
        NodeOutput out;
        out.camera_id = "cam" + std::to_string(camera);
        out.stamp_ns = t;
        out.T_world_cam = T_world_cam[static_cast<std::size_t>(camera)];
        const Isometry3d T_cam_world = out.T_world_cam.inverse();
        // Periodic with the benchmark's replay period (300 frames at 30 Hz), so the replay
        // continues the motion seamlessly.
        const double s = 2 * M_PI * ToSeconds(t) / (300 * 33'333'333e-9);
        for (int p = 0; p < people; ++p) {
            const Eigen::Vector3d base(1.2 * (p % 8) + 0.3 * std::sin(s + p), 1.2 * (p / 8) + 0.3 * std::cos(s + p), 0);
            Skeleton3D sk;
            for (int j = 0; j < kNumJoints; ++j) {
                Joint3D& q = sk.joints[static_cast<std::size_t>(j)];
                const Eigen::Vector3d w = base + Eigen::Vector3d(0.05 * (j % 4), 0.04 * (j % 3), 0.1 * j) +
                                          Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
                q.position = T_cam_world * w;
                q.covariance = 4e-4 * Eigen::Matrix3d::Identity();
                q.valid = true;
            }
            out.skeletons.push_back(sk);
        }
        return out;
    }
};

void RunTracker(benchmark::State& state, const track::SkeletonTrackerConfig& cfg) {
    const int people = static_cast<int>(state.range(0)), cameras = static_cast<int>(state.range(1));
    Crowd crowd(people, cameras);
    track::SkeletonTracker tracker(cfg);
    // Pre-generate inputs (generation is not the master's cost); 30 Hz per camera, staggered.
    std::vector<NodeOutput> inputs;
    for (int f = 0; f < 300; ++f)
        for (int c = 0; c < cameras; ++c)
            inputs.push_back(crowd.Input(1'000'000'000 + f * 33'333'333LL + c * 33'333'333LL / cameras, c));
    for (int i = 0; i < 60; ++i) tracker.Process(inputs[static_cast<std::size_t>(i) % inputs.size()]);  // tracks exist
    std::size_t k = 60;
    Stamp shift = 0;
    for (auto _ : state) {
        if (k == inputs.size()) {  // wrap in time, not backwards
            k = 0;
            shift += 300 * 33'333'333LL;
        }
        NodeOutput in = inputs[k++];
        in.stamp_ns += shift;
        tracker.Process(in);
    }
    state.SetItemsProcessed(state.iterations() * people);  // skeleton detections
    state.counters["tracks"] = static_cast<double>(tracker.size());
    state.counters["us_per_skeleton"] = benchmark::Counter(static_cast<double>(state.iterations() * people),
                                                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                                                           benchmark::Counter::kIs1000);
}

void BM_MasterSkeletonSet(benchmark::State& state) { RunTracker(state, {}); }
BENCHMARK(BM_MasterSkeletonSet)
    ->ArgsProduct({{1, 5, 10, 20, 40}, {4}})
    ->ArgsProduct({{20}, {1, 2, 8}})
    ->ArgNames({"people", "cameras"})
    ->Unit(benchmark::kMicrosecond);

// With the baselines kept beside the UKF (what percept eval runs): MAF_30, MAF_40, view samples.
void BM_MasterWithBaselines(benchmark::State& state) {
    track::SkeletonTrackerConfig cfg;
    cfg.maf_windows = {30, 40};
    cfg.keep_view_samples = true;
    RunTracker(state, cfg);
}
BENCHMARK(BM_MasterWithBaselines)->Args({20, 4})->ArgNames({"people", "cameras"})->Unit(benchmark::kMicrosecond);

// Floor 1: one joint's UKF predict + update (a 20-person set does 360 of them).
void BM_UkfJointUpdate(benchmark::State& state) {
    track::UnscentedKalmanFilter f(Eigen::Vector3d(1, 2, 1), 1e-3 * Eigen::Matrix3d::Identity(), {});
    const Eigen::Matrix3d R = 4e-4 * Eigen::Matrix3d::Identity();
    double t = 0;
    for (auto _ : state) {
        f.Predict(0.033);
        t += 0.033;
        f.Update(Eigen::Vector3d(1 + 0.1 * std::sin(t), 2, 1), R);
    }
    benchmark::DoNotOptimize(f.position());
}
BENCHMARK(BM_UkfJointUpdate);

// Floor 2: the assignment alone on an n x n cost matrix.
void BM_HungarianAlone(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0, 10);
    Eigen::MatrixXd cost(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) cost(i, j) = u(rng);
    for (auto _ : state) benchmark::DoNotOptimize(track::AssignWithGate(cost, 1e9));
}
BENCHMARK(BM_HungarianAlone)->Arg(5)->Arg(20)->Arg(40)->ArgName("n")->Unit(benchmark::kMicrosecond);

// The camera node on a rendered Kinect v2 frame of the office (3 people).
void RunNode(benchmark::State& state, const std::string& estimator, bool people_detection = false) {
    if (estimator == "posenet" && nn::TryFindModelFile(nn::kPoseNetModel).empty())
        return state.SkipWithError("PoseNet not found: run scripts/fetch-models.sh");
    if (estimator == "movenet" && nn::TryFindModelFile(nn::kMoveNetModel).empty())
        return state.SkipWithError("MoveNet not found: run scripts/fetch-models.sh");
    sim::Scenario s = sim::LoadScenario(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/office-4cam.yaml");
    s.duration_s = 3;
    sim::SimOptions so;
    so.labels = false;
    sim::Simulator sim(std::move(s), so);
    const sim::SimFrame f = sim.Render(0, 60, 2.0);
    pipeline::PipelineConfig cfg;
    cfg.estimator = estimator;
    cfg.posenet.threads = 1;
    cfg.movenet.threads = 1;
    cfg.people_detection = people_detection;
    pipeline::CameraNode node(sim.network().cameras[0], cfg, 0);
    std::size_t people = node.Process(f.frame, &f.truth).skeletons.size();  // warm up (first forward allocates)
    for (auto _ : state) people = node.Process(f.frame, &f.truth).skeletons.size();
    state.counters["people"] = static_cast<double>(people);
    state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// Skeletons only (2D estimate + lifting), and with the node's people detection as `percept run`
// does by default (cloud, ground, clusters, HOG + SVM).
void BM_NodeOracle(benchmark::State& state) { RunNode(state, "oracle"); }
void BM_NodeOracleWithPeople(benchmark::State& state) { RunNode(state, "oracle", true); }
void BM_NodePoseNet(benchmark::State& state) { RunNode(state, "posenet"); }
void BM_NodeMoveNet(benchmark::State& state) { RunNode(state, "movenet"); }
BENCHMARK(BM_NodeOracle)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_NodeOracleWithPeople)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_NodePoseNet)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_NodeMoveNet)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
