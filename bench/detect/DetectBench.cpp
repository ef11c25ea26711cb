// People detection on one core: percept's detector (ground from the calibration, voxel grid,
// clustering, head-based sub-clusters, HOG + SVM) on a rendered Kinect v2 (512x424) and Kinect
// v1 (640x480) cloud, side by side with PCL's GroundBasedPeopleDetectionApp with its own HOG + SVM
// on the very same cloud, colors and floor. Counters: people found within 0.5 m of the truth
// (of `truth` people well seen), candidates. And the master's people tracker: cost per detection
// with 50 tracks.
#include "percept/cloud/CloudGenerator.hpp"
#include "percept/detect/PclPeople.hpp"
#include "percept/detect/PeopleDetector.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/sim/Simulator.hpp"
#include "percept/track/PeopleTracker.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

namespace {

using namespace percept;
namespace fs = std::filesystem;

struct Input {
    Intrinsics K;
    PointCloud cloud;
    ColorImage color;
    detect::Plane ground;
    Isometry3d T_world_cam;
    GroundTruthFrame truth;
    int seen = 0;  // people with >= 14 visible joints
};

const Input& Get(int which) {
    static std::map<int, Input> inputs;
    auto it = inputs.find(which);
    if (it != inputs.end()) return it->second;
    const fs::path dir = fs::path(PERCEPT_SOURCE_DIR) / "config/scenarios";
    auto s = sim::LoadScenario(dir / (which == 0 ? "crowd-8cam.yaml" : "single-person-2kinect1.yaml"));
    s.duration_s = 6;
    sim::Simulator sim(std::move(s), sim::SimOptions{.labels = false});
    const double t = 4.0;
    const auto f = sim.Render(which == 0 ? 1 : 0, 120, t);
    Input in{*f.frame.camera->depth, {}, f.frame.color, detect::Plane::FromCalibration(f.frame.T_world_cam),
             f.frame.T_world_cam, sim.TruthAt(t)};
    cloud::CloudConfig cc;
    cc.depth_unit_m = f.frame.camera->depth_unit_m;
    cloud::CloudGenerator(in.K, cc).Process(f.frame.depth, nullptr, nullptr, in.cloud);
    for (const auto& p : f.truth.people) {
        int n = 0;
        for (const auto& j : p.joints) n += j.state == JointProjection::kVisible;
        in.seen += n >= 14;
    }
    return inputs.emplace(which, std::move(in)).first->second;
}

int Found(const Input& in, const std::vector<Eigen::Vector3d>& tops) {
    int n = 0;
    for (const auto& p : in.truth.people)
        for (const auto& top : tops)
            if ((p.position.head<2>() - (in.T_world_cam * top).head<2>()).norm() < 0.5) {
                ++n;
                break;
            }
    return n;
}

void Label(benchmark::State& state, const Input& in) {
    state.SetLabel(std::to_string(in.K.width()) + "x" + std::to_string(in.K.height()));
}

void BM_Percept(benchmark::State& state) {
    const Input& in = Get(static_cast<int>(state.range(0)));
    const auto classifier = detect::HogSvmClassifier::Load(nn::FindModelFile("percept/person_hog_color.yaml"));
    detect::PeopleDetector det(in.K, {}, classifier);
    const detect::ByteImage image(in.color.data(), in.color.width(), in.color.height(), 3);
    detect::DetectResult r;
    for (auto _ : state) {
        r = det.Detect(in.cloud, &image, in.ground);
        benchmark::DoNotOptimize(r.people.data());
    }
    std::vector<Eigen::Vector3d> tops;
    for (const auto& p : r.people) tops.push_back(p.top_cam);
    state.counters["found"] = Found(in, tops);
    state.counters["people"] = double(r.people.size());
    state.counters["truth"] = in.seen;
    state.counters["candidates"] = double(r.candidates.size());
    Label(state, in);
}

void BM_Pcl(benchmark::State& state) {
    const Input& in = Get(static_cast<int>(state.range(0)));
    const fs::path svm = fs::path(PERCEPT_SOURCE_DIR) / "../shared/data/pcl_people/trainedLinearSVMForPeopleDetectionWithHOG.yaml";
    if (!fs::exists(svm)) {
        state.SkipWithError("PCL's classifier (../shared/data/pcl_people) not found");
        return;
    }
    detect::PclPeopleDetector det(in.K, svm);
    const detect::ByteImage image(in.color.data(), in.color.width(), in.color.height(), 3);
    det.SetInput(in.cloud, image);
    std::vector<detect::Candidate> out;
    for (auto _ : state) {
        det.Detect(in.ground, out);
        benchmark::DoNotOptimize(out.data());
    }
    std::vector<Eigen::Vector3d> tops;
    int accepted = 0;
    for (const auto& c : out)
        if (c.accepted) tops.push_back(c.detection.top_cam), ++accepted;
    state.counters["found"] = Found(in, tops);
    state.counters["people"] = accepted;
    state.counters["truth"] = in.seen;
    state.counters["candidates"] = double(out.size());
    Label(state, in);
}

// Percept's detector without the classifier: the geometry alone.
void BM_PerceptGeometry(benchmark::State& state) {
    const Input& in = Get(static_cast<int>(state.range(0)));
    detect::PeopleDetector det(in.K);
    for (auto _ : state) benchmark::DoNotOptimize(det.Detect(in.cloud, nullptr, in.ground).candidates.size());
    Label(state, in);
}

// 50 people on a grid walking; each call: one camera's 50 detections.
void BM_PeopleTracker(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    track::PeopleTracker tracker;
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0, 0.05);
    Stamp t = 1'000'000'000;
    std::vector<track::WorldDetection> dets(static_cast<std::size_t>(n));
    auto fill = [&] {
        const double s = t * 1e-9;
        for (int i = 0; i < n; ++i) {
            dets[static_cast<std::size_t>(i)].position = {1.2 * (i % 10) + 0.3 * std::sin(s) + noise(rng),
                                                          1.2 * (i / 10) + 0.3 * std::cos(s) + noise(rng)};
            dets[static_cast<std::size_t>(i)].height_m = 1.7;
            dets[static_cast<std::size_t>(i)].range_m = 4;
        }
    };
    for (int k = 0; k < 10; ++k, t += 33'000'000) fill(), tracker.Process(t, dets);
    for (auto _ : state) {
        state.PauseTiming();
        t += 33'000'000;
        fill();
        state.ResumeTiming();
        tracker.Process(t, dets);
    }
    state.SetItemsProcessed(state.iterations() * n);
    state.counters["tracks"] = double(tracker.Tracks(t).size());
}

BENCHMARK(BM_Percept)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pcl)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PerceptGeometry)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PeopleTracker)->Arg(50)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
