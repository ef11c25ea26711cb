// The depth-only skeleton on one core, per person: the whole multi-view path (fusion, frontal
// view, virtual image, forest, joints) with its stages, side by side with baselines on the same
// inputs: percept's point-to-plane ICP against PCL's IterativeClosestPoint (point-to-point, SVD,
// same downsampled clouds, 30 iterations, 5 cm correspondences), and the forest's inference
// against a naive one (checked pixel access, a fresh distribution per pixel). Inputs: the people
// of office-4cam at t = 4 s seen by its 4 Kinect v2 (the simulator's person masks). Counters:
// points, foreground pixels, the loaded forest's memory.
#include "percept/fusion/BodyParts.hpp"
#include "percept/fusion/DepthSkeleton.hpp"
#include "percept/nn/ModelPath.hpp"
#include "percept/sim/Scenario.hpp"
#include "percept/sim/Simulator.hpp"
#include "percept/train/BodyPartTraining.hpp"

#include <benchmark/benchmark.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <filesystem>
#include <map>

namespace {

using namespace percept;

struct Input {
    std::shared_ptr<const fusion::BodyPartForest> forest;
    std::vector<std::vector<fusion::PersonView>> people;  // each person's views
    std::vector<fusion::FacingHints> hints;               // each person's: the true facing as the previous one
    fusion::DepthSkeletonResult fused;                    // of the first person: its virtual image
    std::vector<Eigen::Vector3f> source, target;          // two views of the first person, world frame
};

const Input& Get() {
    static Input in = [] {
        Input r;
        r.forest = std::make_shared<const fusion::BodyPartForest>(
            fusion::BodyPartForest::Load(nn::FindModelFile("percept/body_parts_forest.bpf")));
        auto s = sim::LoadScenario(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/office-4cam.yaml");
        s.duration_s = 6;
        const sim::Simulator sim(std::move(s));
        const auto views = train::TruthViews(sim, train::RenderInstant(sim, 4.0), 500);
        for (const auto& p : sim.TruthAt(4.0).people) {
            std::vector<fusion::PersonView> v;
            for (const auto& lv : views)
                if (lv.person_id == p.id) v.push_back(lv.view);
            if (v.size() < 2) continue;
            r.people.push_back(std::move(v));
            fusion::FacingHints h;
            h.previous = train::TruthFacing(p.skeleton);
            r.hints.push_back(h);
        }
        const fusion::DepthSkeletonEstimator est(r.forest);
        r.fused = est.EstimateFused(r.people.front(), {});
        for (int k = 0; k < 2; ++k)
            for (const auto& p : r.people.front()[static_cast<std::size_t>(k)].points_cam)
                (k ? r.source : r.target).push_back((r.people.front()[static_cast<std::size_t>(k)].T_world_cam * p.cast<double>()).cast<float>());
        return r;
    }();
    return in;
}

void BM_DepthSkeletonFused(benchmark::State& state) {
    const Input& in = Get();
    fusion::DepthSkeletonConfig c;
    c.stride = static_cast<int>(state.range(0));
    if (state.range(1) == 0) c.refine_facing_deg = 0;  // the baseline: one labelling per person
    const bool hints = state.range(2) == 1;             // 0: no facing cue (the worst case for refining)
    const fusion::DepthSkeletonEstimator est(in.forest, c);
    std::size_t i = 0, ok = 0, refined = 0;
    for (auto _ : state) {
        const std::size_t k = i++ % in.people.size();
        const auto r = est.EstimateFused(in.people[k], hints ? in.hints[k] : fusion::FacingHints{});
        ok += r.ok();
        refined += r.facing_refined;
        benchmark::DoNotOptimize(r.skeleton);
    }
    state.counters["ok"] = benchmark::Counter(static_cast<double>(ok), benchmark::Counter::kAvgIterations);
    state.counters["refined"] = benchmark::Counter(static_cast<double>(refined), benchmark::Counter::kAvgIterations);
    state.counters["forest_MB"] = static_cast<double>(in.forest->MemoryBytes()) / 1e6;
}
BENCHMARK(BM_DepthSkeletonFused)
    ->ArgNames({"stride", "refine", "hints"})
    ->Args({1, 1, 1})
    ->Args({2, 1, 1})
    ->Args({1, 0, 1})
    ->Args({1, 1, 0})
    ->Args({1, 0, 0})
    ->Unit(benchmark::kMillisecond);

void BM_DepthSkeletonSingle(benchmark::State& state) {
    const Input& in = Get();
    const fusion::DepthSkeletonEstimator est(in.forest);
    std::size_t i = 0;
    for (auto _ : state) {
        const auto& v = in.people[i++ % in.people.size()];
        benchmark::DoNotOptimize(est.EstimateSingle(v.front(), {}).skeleton);
    }
}
BENCHMARK(BM_DepthSkeletonSingle)->Unit(benchmark::kMillisecond);

void BM_IcpPercept(benchmark::State& state) {
    const Input& in = Get();
    fusion::IcpConfig c;
    c.point_to_plane = state.range(0) == 1;
    c.min_improvement = -1;  // always run to the end
    for (auto _ : state) benchmark::DoNotOptimize(fusion::AlignIcp(in.source, in.target, c));
    state.counters["points"] = static_cast<double>(in.source.size() + in.target.size());
}
BENCHMARK(BM_IcpPercept)->ArgName("point_to_plane")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_IcpPcl(benchmark::State& state) {
    const Input& in = Get();
    const auto src = fusion::VoxelDownsample(in.source, 0.03), tgt = fusion::VoxelDownsample(in.target, 0.03);
    pcl::PointCloud<pcl::PointXYZ>::Ptr s(new pcl::PointCloud<pcl::PointXYZ>), t(new pcl::PointCloud<pcl::PointXYZ>);
    for (const auto& p : src) s->push_back({p.x(), p.y(), p.z()});
    for (const auto& p : tgt) t->push_back({p.x(), p.y(), p.z()});
    for (auto _ : state) {
        pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
        icp.setInputSource(s);
        icp.setInputTarget(t);
        icp.setMaximumIterations(30);
        icp.setMaxCorrespondenceDistance(0.05);
        pcl::PointCloud<pcl::PointXYZ> out;
        icp.align(out);
        benchmark::DoNotOptimize(icp.getFinalTransformation());
    }
}
BENCHMARK(BM_IcpPcl)->Unit(benchmark::kMillisecond);

void BM_ForestClassify(benchmark::State& state) {
    const Input& in = Get();
    const auto& im = in.fused.image.depth;
    LabelImage labels;
    std::size_t fg = 0;
    for (std::size_t i = 0; i < im.size(); ++i) fg += im.data()[i] < in.forest->far_m();
    for (auto _ : state) {
        in.forest->Classify(im, static_cast<float>(in.fused.intrinsics.fx()), static_cast<float>(in.fused.intrinsics.fy()), labels);
        benchmark::DoNotOptimize(labels.data());
    }
    state.counters["pixels"] = static_cast<double>(fg);
    state.counters["ns_per_pixel"] = benchmark::Counter(static_cast<double>(fg), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert) ;
}
BENCHMARK(BM_ForestClassify)->Unit(benchmark::kMillisecond);

// The baseline: a naive, independent evaluation: per pixel and tree a recursive descent in
// double precision with checked pixel access, the distribution summed in a map.
int NaiveLeaf(const fusion::BodyPartForest::Tree& t, int node, const DepthImageF& im, int x, int y, double d0, double fx,
              double fy, double far) {
    const auto& n = t.nodes[static_cast<std::size_t>(node)];
    if (n.left < 0) return n.right;
    const auto probe = [&](double ox, double oy) {
        const int px = x + static_cast<int>(std::lround(ox * fx / d0)), py = y + static_cast<int>(std::lround(oy * fy / d0));
        if (!im.Contains(px, py)) return far;
        const double v = im.At(px, py);
        return v > 0 && v < far ? v : far;
    };
    const double a = probe(n.ux, n.uy);
    const double b = n.vx == 0 && n.vy == 0 ? d0 : probe(n.vx, n.vy);
    return NaiveLeaf(t, (a - b) < n.threshold ? n.left : n.right, im, x, y, d0, fx, fy, far);
}

void BM_ForestClassifyNaive(benchmark::State& state) {
    const Input& in = Get();
    const auto& im = in.fused.image.depth;
    const double fx = in.fused.intrinsics.fx(), fy = in.fused.intrinsics.fy(), far = in.forest->far_m();
    LabelImage labels(im.width(), im.height()), fast;
    for (auto _ : state) {
        for (int y = 0; y < im.height(); ++y)
            for (int x = 0; x < im.width(); ++x) {
                const double d = im.At(x, y);
                labels(x, y) = 0;
                if (!(d > 0 && d < far)) continue;
                std::map<int, double> sums;
                for (const auto& t : in.forest->tree_data()) {
                    const int leaf = NaiveLeaf(t, 0, im, x, y, d, fx, fy, far);
                    for (int c = 1; c < fusion::kNumLabels; ++c)
                        sums[c] += t.leaves[static_cast<std::size_t>(leaf) * fusion::kNumLabels + static_cast<std::size_t>(c)];
                }
                int best = 1;
                for (const auto& [c, v] : sums)
                    if (v > sums[best]) best = c;
                labels(x, y) = static_cast<std::uint8_t>(best);
            }
        benchmark::DoNotOptimize(labels.data());
    }
    // Both give the same labels (float vs double rounding of an offset can flip a rare pixel).
    in.forest->Classify(im, static_cast<float>(fx), static_cast<float>(fy), fast);
    std::size_t same = 0, n = 0;
    for (std::size_t i = 0; i < labels.size(); ++i)
        if (labels.data()[i] || fast.data()[i]) ++n, same += labels.data()[i] == fast.data()[i];
    state.counters["agree"] = n ? static_cast<double>(same) / static_cast<double>(n) : 1.0;
}
BENCHMARK(BM_ForestClassifyNaive)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
