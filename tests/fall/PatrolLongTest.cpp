// Four whole patrols of home-patrol with the shipped models (ctest -L long, ~8 min): every lying
// person is reported exactly once in each patrol (the seed's Table 6.7), and at most one false
// report over the four patrols (issue 8's target; measured: 0, docs/results-fall.md).
#include "percept/eval/FallExperiment.hpp"
#include "percept/nn/ModelPath.hpp"

#include "TestSupport.hpp"

namespace percept::eval {
namespace {

TEST(FallPatrol, FourPatrolsReportEveryLyingPersonOnceWithAtMostOneFalsePositive) {
    const auto p = nn::TryFindModelFile("percept/fall_patch_svm.yaml");
    const auto c = nn::TryFindModelFile("percept/fall_cluster_svm.yaml");
    if (p.empty() || c.empty()) GTEST_SKIP() << "shipped fall models not found";
    train::FallModels m;
    m.patch = std::make_shared<fall::FallModel>(fall::FallModel::Load(p, fall::ModelKind::kPatch));
    m.cluster = std::make_shared<fall::FallModel>(fall::FallModel::Load(c, fall::ModelKind::kCluster));
    const sim::Scenario base = sim::LoadScenario(std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/scenarios/home-patrol.yaml");
    std::size_t fps = 0;
    for (int k = 0; k < 4; ++k) {
        const PatrolResult r = RunFallPatrol(PatrolVariant(base, k), m, {});
        SCOPED_TRACE(r.scenario);
        EXPECT_EQ(r.lying, 4u);
        EXPECT_EQ(r.found_once, r.lying);
        EXPECT_EQ(r.found_twice, 0u);
        fps += r.false_positives;
    }
    EXPECT_LE(fps, 1u);
}

}  // namespace
}  // namespace percept::eval
