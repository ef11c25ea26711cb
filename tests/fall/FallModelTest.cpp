#include "percept/fall/FallModel.hpp"

#include "TestSupport.hpp"

#include <fstream>
#include <random>

namespace percept::fall {
namespace {

// Two Gaussian classes apart along every feature.
TrainingSet Blobs(int features, int n, double gap, std::uint32_t seed) {
    TrainingSet s;
    s.features = features;
    std::mt19937 rng(seed);
    std::normal_distribution<float> g(0, 1);
    std::vector<float> row(static_cast<std::size_t>(features));
    for (int i = 0; i < n; ++i) {
        const bool pos = i % 2 == 0;
        for (auto& v : row) v = g(rng) + (pos ? static_cast<float>(gap) : 0.f);
        s.Add(row, pos);
    }
    return s;
}

double Accuracy(const FallModel& m, const TrainingSet& s) {
    int ok = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const std::span<const float> row(s.x.data() + i * s.features, static_cast<std::size_t>(s.features));
        ok += (m.Score(row) > 0) == (s.y[i] == 1);
    }
    return double(ok) / double(s.size());
}

TEST(FallModel, SvmSeparatesTwoClassesAndKeepsItsSignThroughAFile) {
    const TrainingSet train = Blobs(16, 400, 1.0, 1), test = Blobs(16, 400, 1.0, 2);
    SvmParams p;
    p.grid_search = false;
    const FallModel m = FallModel::TrainSvm(ModelKind::kPatch, train, p);
    EXPECT_GT(Accuracy(m, test), 0.9);
    test::TempDir dir;
    m.Save(dir / "m.yaml");
    const FallModel back = FallModel::Load(dir / "m.yaml", ModelKind::kPatch);
    for (std::size_t i = 0; i < 20; ++i) {
        const std::span<const float> row(test.x.data() + i * 16, 16);
        EXPECT_FLOAT_EQ(m.Score(row), back.Score(row));
    }
    EXPECT_DOUBLE_EQ(back.c(), 62.5);
}

TEST(FallModel, BatchScoresEqualSingleScores) {
    const TrainingSet train = Blobs(16, 300, 0.8, 8), test = Blobs(16, 50, 0.8, 9);
    SvmParams p;
    p.grid_search = false;
    p.gamma = 0.05;
    const FallModel m = FallModel::TrainSvm(ModelKind::kPatch, train, p);
    std::vector<float> rows = test.x, batch(test.size());
    rows[3] = NAN;  // row 0 is not finite
    m.ScoreBatch(rows, batch);
    EXPECT_EQ(batch[0], -std::numeric_limits<float>::infinity());
    for (std::size_t i = 1; i < test.size(); ++i)
        EXPECT_NEAR(batch[i], m.Score(std::span<const float>(rows.data() + i * 16, 16)), 1e-4f) << i;
}

TEST(FallModel, GridSearchPicksFromTheSeedsGrid) {
    const TrainingSet train = Blobs(9, 200, 1.5, 3);
    SvmParams p;
    p.k_fold = 3;
    const FallModel m = FallModel::TrainSvm(ModelKind::kCluster, train, p);
    // C in 0.1 * 5^k, gamma in 1e-5 * 15^k (Sec. 6.3.1).
    const double kc = std::log(m.c() / 0.1) / std::log(5.0), kg = std::log(m.gamma() / 1e-5) / std::log(15.0);
    EXPECT_NEAR(kc, std::round(kc), 1e-6);
    EXPECT_NEAR(kg, std::round(kg), 1e-6);
    EXPECT_GT(Accuracy(m, Blobs(9, 200, 1.5, 4)), 0.85);
}

TEST(FallModel, ForestScoresInMinusOneToOne) {
    const TrainingSet train = Blobs(3, 300, 2.0, 5);
    const FallModel m = FallModel::TrainForest(train, {});
    EXPECT_GT(Accuracy(m, Blobs(3, 300, 2.0, 6)), 0.85);
    const float row[3] = {10, 10, 10};
    EXPECT_GT(m.Score(row), 0.5f);
    EXPECT_LE(m.Score(row), 1.f);
}

TEST(FallModel, BadFilesAndKindsGiveClearErrors) {
    test::TempDir dir;
    SvmParams p;
    p.grid_search = false;
    const FallModel m = FallModel::TrainSvm(ModelKind::kCluster, Blobs(9, 100, 2.0, 7), p);
    m.Save(dir / "cluster.yaml");
    auto message = [](const auto& fn) {
        try {
            fn();
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message([&] { FallModel::Load(dir / "missing.yaml", ModelKind::kPatch); }).find("no such model file"),
              std::string::npos);
    EXPECT_NE(message([&] { FallModel::Load(dir / "cluster.yaml", ModelKind::kPatch); }).find("a 'cluster' model, but a 'patch' model"),
              std::string::npos);
    // Truncated: the first half of the file.
    std::ifstream in(dir / "cluster.yaml");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir / "half.yaml") << text.substr(0, text.size() / 2);
    EXPECT_NE(message([&] { FallModel::Load(dir / "half.yaml", ModelKind::kCluster); }), "no error");
    std::ofstream(dir / "other.yaml") << "%YAML:1.0\n---\nfoo: 1\n";
    EXPECT_NE(message([&] { FallModel::Load(dir / "other.yaml", ModelKind::kCluster); }).find("not a percept fall model"),
              std::string::npos);
    // A top level that is a list: OpenCV asserted (a cv::Exception escaped; found by fuzz_fall_model).
    std::ofstream(dir / "list.yaml") << "%YAML:1.0\n--- [1, 2, 3]\n";
    const std::string list_msg = message([&] { FallModel::Load(dir / "list.yaml", ModelKind::kCluster); });
    EXPECT_NE(list_msg.find("list.yaml"), std::string::npos) << list_msg;
    std::ofstream(dir / "junk.yaml") << "\x01\x02 not yaml at all {{{";
    EXPECT_NE(message([&] { FallModel::Load(dir / "junk.yaml", ModelKind::kCluster); }), "no error");
    // Hostile files that crashed or were accepted: an out-of-range support vector index, a
    // negative or short sv_count, NaN in the scaling, absurd nesting, an absurd size.
    auto edited = [&](const std::string& from, const std::string& to, const char* out) {
        std::string t = text;
        const auto at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) t.replace(at, from.size(), to);
        std::ofstream(dir / out) << t;
        return dir / out;
    };
    const auto index_at = text.find("index: [ ");
    ASSERT_NE(index_at, std::string::npos);
    const auto first_index = text.substr(index_at, text.find(',', index_at) - index_at);  // "index: [ 12"
    EXPECT_NE(message([&] { FallModel::Load(edited(first_index, "index: [ 99999", "idx.yaml"), ModelKind::kCluster); })
                  .find("outside"),
              std::string::npos);
    const auto count_at = text.find("sv_count: ");
    const auto count = text.substr(count_at, text.find('\n', count_at) - count_at);
    for (const char* bad : {"sv_count: -5", "sv_count: 3"}) {
        const std::string msg = message([&] { FallModel::Load(edited(count, bad, "count.yaml"), ModelKind::kCluster); });
        EXPECT_NE(msg.find("count.yaml"), std::string::npos) << bad << ": " << msg;
        EXPECT_EQ(msg.find("internal"), std::string::npos) << msg;
    }
    const auto mean_at = text.find("mean: [ ");
    ASSERT_NE(mean_at, std::string::npos);
    const std::string first_mean = text.substr(mean_at, text.find(',', mean_at) - mean_at);  // "mean: [ 1.2e+00"
    EXPECT_NE(message([&] { FallModel::Load(edited(first_mean, "mean: [ .Nan", "nan.yaml"), ModelKind::kCluster); })
                  .find("not finite"),
              std::string::npos);
    std::ofstream(dir / "deep.yaml") << "%YAML:1.0\n---\npercept_fall_model: 1\nx: " << std::string(100000, '[');
    EXPECT_NE(message([&] { FallModel::Load(dir / "deep.yaml", ModelKind::kCluster); }).find("nested deeper"),
              std::string::npos);
    // One class only, wrong feature count.
    TrainingSet one;
    one.features = 9;
    const std::vector<float> row(9, 1.f);
    one.Add(row, true);
    EXPECT_THROW(FallModel::TrainSvm(ModelKind::kCluster, one, p), Error);
    EXPECT_THROW(FallModel::TrainSvm(ModelKind::kPatch, Blobs(9, 10, 1, 1), p), Error);
    const float nan_row[9] = {NAN, 0, 0, 0, 0, 0, 0, 0, 0};
    EXPECT_LT(m.Score(nan_row), 0.f);
    EXPECT_THROW(m.Score(std::span<const float>(nan_row, 3)), Error);
}

}  // namespace
}  // namespace percept::fall
