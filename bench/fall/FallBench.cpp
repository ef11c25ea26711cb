// Fallen-person detection on one core, stage by stage (seed thesis Table 6.8): percept's
// single-view detector on a rendered home-patrol Kinect v2 frame (512x424) from the robot, side
// by side with the same stages called with PCL's defaults (PCL's SACSegmentation for the two
// floor planes and StatisticalOutlierRemoval with its k-d tree, on every pixel). Both use the
// shipped models. Counters: mean milliseconds per stage, ROI points, patches, detections.
#include "percept/cloud/CloudGenerator.hpp"
#include "percept/fall/FallDetector.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/sim/Simulator.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

namespace {

using namespace percept;
namespace fs = std::filesystem;

struct Input {
    PointCloud cloud;
    Isometry3d T_base_cam;
};

const Input& Get(double t) {
    static std::map<double, Input> inputs;
    auto it = inputs.find(t);
    if (it != inputs.end()) return it->second;
    auto s = sim::LoadScenario(fs::path(PERCEPT_SOURCE_DIR) / "config/scenarios/home-patrol.yaml");
    s.duration_s = t + 1;
    sim::Simulator sim(std::move(s), sim::SimOptions{.labels = false});
    const auto f = sim.Render(0, static_cast<std::int64_t>(t * 15), t);
    Input in;
    in.T_base_cam = sim.RobotPose(t).inverse() * f.frame.T_world_cam;
    cloud::CloudConfig cc;
    cc.depth_unit_m = f.frame.camera->depth_unit_m;
    cloud::CloudGenerator(*f.frame.camera->depth, cc).Process(f.frame.depth, nullptr, nullptr, in.cloud);
    return inputs.emplace(t, std::move(in)).first->second;
}

std::shared_ptr<const fall::FallModel> Model(const char* name, fall::ModelKind kind) {
    static std::map<std::string, std::shared_ptr<const fall::FallModel>> models;
    auto& m = models[name];
    if (!m) m = std::make_shared<fall::FallModel>(fall::FallModel::Load(nn::FindModelFile(fs::path("percept") / name), kind));
    return m;
}

void BM_FallDetector(benchmark::State& state, bool pcl, double t, int stride = 3) {
    const Input& in = Get(t);
    fall::FallDetectorConfig cfg;
    cfg.pcl_stages = pcl;
    cfg.stride = stride;
    fall::FallDetector det(cfg, Model("fall_patch_svm.yaml", fall::ModelKind::kPatch),
                           Model("fall_cluster_svm.yaml", fall::ModelKind::kCluster));
    fall::FallStageTimes sum;
    std::size_t n = 0, roi = 0, patches = 0, dets = 0, outliers = 0;
    for (auto _ : state) {
        const fall::FallResult r = det.Detect(in.cloud, in.T_base_cam);
        benchmark::DoNotOptimize(r.candidates.data());
        sum += r.times;
        ++n, roi = r.roi_points, patches = r.patches.size(), dets = r.Detections(), outliers = r.outliers;
    }
    sum *= n ? 1.0 / double(n) : 0;
    state.counters["pre_ms"] = sum.preprocess_ms;
    state.counters["floor_ms"] = sum.floor_ms;
    state.counters["sor_ms"] = sum.outliers_ms;
    state.counters["supervox_ms"] = sum.supervoxels_ms;
    state.counters["feat_ms"] = sum.patch_features_ms;
    state.counters["svm1_ms"] = sum.classify_patches_ms;
    state.counters["clust_ms"] = sum.cluster_features_ms;
    state.counters["svm2_ms"] = sum.classify_clusters_ms;
    state.counters["roi_points"] = static_cast<double>(roi);
    state.counters["patches"] = static_cast<double>(patches);
    state.counters["outliers"] = static_cast<double>(outliers);
    state.counters["detections"] = static_cast<double>(dets);
    state.counters["fps"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}

// t = 5 s: the robot faces a person lying 5 m ahead; t = 40 s: a furnished corner.
BENCHMARK_CAPTURE(BM_FallDetector, percept_t5, false, 5.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FallDetector, pcl_defaults_t5, true, 5.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FallDetector, percept_t40, false, 40.0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FallDetector, percept_stride2_t5, false, 5.0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FallDetector, percept_stride1_t5, false, 5.0, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FallDetector, pcl_defaults_t40, true, 40.0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
