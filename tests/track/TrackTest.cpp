#include "percept/track/Filters.hpp"
#include "percept/track/Hungarian.hpp"

#include "TestSupport.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>

namespace percept::track {
namespace {

// The best total cost over every assignment of min(n, m) pairs, by enumeration.
double BruteForce(const Eigen::MatrixXd& c) {
    const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
    const bool t = n > m;
    const Eigen::MatrixXd a = t ? Eigen::MatrixXd(c.transpose()) : c;
    const int rows = static_cast<int>(a.rows()), cols = static_cast<int>(a.cols());
    std::vector<int> perm(cols);
    std::iota(perm.begin(), perm.end(), 0);
    double best = std::numeric_limits<double>::infinity();
    do {
        double s = 0;
        for (int i = 0; i < rows; ++i) s += a(i, perm[i]);
        best = std::min(best, s);
    } while (std::next_permutation(perm.begin(), perm.end()));
    return best;
}

TEST(Hungarian, EqualsBruteForceOnRandomRectangularProblems) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0, 10);
    std::uniform_int_distribution<int> size(1, 6);
    for (int trial = 0; trial < 300; ++trial) {
        const int n = size(rng), m = size(rng);
        Eigen::MatrixXd c(n, m);
        for (int i = 0; i < c.size(); ++i) {
            c.data()[i] = trial % 3 == 0 ? std::floor(u(rng) / 3) : u(rng);  // some with ties
        }
        const std::vector<int> a = SolveAssignment(c);
        ASSERT_EQ(static_cast<int>(a.size()), n);
        double total = 0;
        int assigned = 0;
        std::vector<int> used(m, 0);
        for (int i = 0; i < n; ++i) {
            if (a[i] < 0) continue;
            ASSERT_LT(a[i], m);
            ASSERT_EQ(used[a[i]]++, 0) << "column used twice";
            total += c(i, a[i]);
            ++assigned;
        }
        EXPECT_EQ(assigned, std::min(n, m));
        EXPECT_NEAR(total, BruteForce(c), 1e-9) << c;
    }
}

TEST(Hungarian, GatingDropsExpensivePairsAndNeverTakesInfinity) {
    Eigen::MatrixXd c(3, 3);
    const double inf = std::numeric_limits<double>::infinity();
    c << 1, 9, 9,   //
        9, 2, inf,  //
        inf, inf, 50;
    auto pairs = AssignWithGate(c, 10);
    std::sort(pairs.begin(), pairs.end());
    ASSERT_EQ(pairs.size(), 2u);  // row 2 would need its 50: beyond the gate
    EXPECT_EQ(pairs[0], std::make_pair(0, 0));
    EXPECT_EQ(pairs[1], std::make_pair(1, 1));
    Eigen::MatrixXd all_inf = Eigen::MatrixXd::Constant(2, 2, inf);
    EXPECT_TRUE(AssignWithGate(all_inf, 1e9).empty());
    EXPECT_TRUE(SolveAssignment(Eigen::MatrixXd(0, 4)).empty());
    EXPECT_EQ(SolveAssignment(Eigen::MatrixXd(3, 0)), std::vector<int>(3, -1));
    Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(2, 2);
    nan(0, 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_ERROR_CONTAINS(SolveAssignment(nan), "must be finite");
    EXPECT_EQ(AssignWithGate(nan, 1.0).size(), 2u);  // NaN treated as never
}

// The most valid pairs (finite, at most the gate), then the least total cost, by enumerating
// every partial assignment of rows to distinct columns.
std::pair<int, double> GatedBruteForce(const Eigen::MatrixXd& c, double gate) {
    const int n = static_cast<int>(c.rows()), m = static_cast<int>(c.cols());
    std::pair<int, double> best{0, 0.0};
    std::vector<char> used(m, 0);
    std::function<void(int, int, double)> visit = [&](int row, int count, double total) {
        if (row == n) {
            if (count > best.first || (count == best.first && total < best.second)) {
                best = {count, total};
            }
            return;
        }
        visit(row + 1, count, total);  // row unassigned
        for (int j = 0; j < m; ++j) {
            const double v = c(row, j);
            if (used[j] || !std::isfinite(v) || v > gate) continue;
            used[j] = 1;
            visit(row + 1, count + 1, total + v);
            used[j] = 0;
        }
    };
    visit(0, 0, 0.0);
    return best;
}

TEST(Hungarian, GatingBeforeSolvingKeepsEveryValidMatch) {
    // The review's case: Munkres on the raw costs picks A-X (1) + B-Y (30), and the gate then
    // drops B-Y; gating first keeps A-Y (20) and B-X (20).
    Eigen::MatrixXd c(2, 2);
    c << 1, 20,  //
        20, 30;
    auto pairs = AssignWithGate(c, 25.9);
    std::sort(pairs.begin(), pairs.end());
    ASSERT_EQ(pairs.size(), 2u);
    EXPECT_EQ(pairs[0], std::make_pair(0, 1));
    EXPECT_EQ(pairs[1], std::make_pair(1, 0));
}

TEST(Hungarian, GatedAssignmentEqualsGatedBruteForce) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-5, 40);
    std::uniform_int_distribution<int> size(1, 5);
    std::bernoulli_distribution never(0.2);
    const double inf = std::numeric_limits<double>::infinity();
    for (int trial = 0; trial < 400; ++trial) {
        const int n = size(rng), m = size(rng);
        Eigen::MatrixXd c(n, m);
        for (int i = 0; i < c.size(); ++i) {
            const double v = trial % 4 == 0 ? std::floor(u(rng) / 10) * 10 : u(rng);  // ties
            c.data()[i] = never(rng) ? (trial % 2 ? inf : std::nan("")) : v;
        }
        const double gate = trial % 5 == 0 ? 1e9 : 20.0;
        const auto pairs = AssignWithGate(c, gate);
        std::vector<char> row_used(n, 0), col_used(m, 0);
        double total = 0;
        for (const auto& [r, col] : pairs) {
            ASSERT_EQ(row_used[r]++, 0) << "row used twice";
            ASSERT_EQ(col_used[col]++, 0) << "column used twice";
            ASSERT_TRUE(std::isfinite(c(r, col)) && c(r, col) <= gate) << c;
            total += c(r, col);
        }
        const auto [count, cost] = GatedBruteForce(c, gate);
        ASSERT_EQ(static_cast<int>(pairs.size()), count) << c << "\ngate " << gate;
        EXPECT_NEAR(total, cost, 1e-9) << c;
    }
}

TEST(Hungarian, NearTiesSurviveLargeCosts) {
    // Valid costs that differ by 1e-6 next to entries far above the gate: the sentinel is
    // bounded by the valid range, so the cheaper pairing still wins.
    Eigen::MatrixXd c(2, 2);
    c << 1.000001, 1.0,  //
        1.0, 1e15;
    const auto pairs = AssignWithGate(c, 10);
    ASSERT_EQ(pairs.size(), 2u);
    Eigen::MatrixXd d(2, 2);
    d << 5.0, 5.000001,  //
        5.000001, 5.0;
    auto q = AssignWithGate(d, 10);
    std::sort(q.begin(), q.end());
    ASSERT_EQ(q.size(), 2u);
    EXPECT_EQ(q[0], std::make_pair(0, 0));
    EXPECT_EQ(q[1], std::make_pair(1, 1));
}

bool SymmetricPositiveDefinite(const Matrix6d& P) {
    if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-9) return false;
    return Eigen::SelfAdjointEigenSolver<Matrix6d>(P).eigenvalues().minCoeff() > 0;
}

TEST(KalmanFilter, TracksAConstantVelocityTargetAndStaysPositiveDefinite) {
    std::mt19937 rng(2);
    std::normal_distribution<double> noise(0, 0.02);
    std::uniform_real_distribution<double> dt(0.01, 0.07);  // asynchronous cameras: irregular
    const Eigen::Vector3d v(1.2, -0.4, 0.0);
    Eigen::Vector3d truth(0, 0, 1);
    const Eigen::Matrix3d R = 0.02 * 0.02 * Eigen::Matrix3d::Identity();
    KalmanFilter kf(truth, R);
    UnscentedKalmanFilter ukf(truth, R);
    double nees = 0;  // normalized estimation error squared: about the state size (6) if consistent
    int nees_n = 0;
    for (int i = 0; i < 300; ++i) {
        const double d = dt(rng);
        truth += v * d;
        const Eigen::Vector3d z = truth + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        kf.Predict(d);
        ukf.Predict(d);
        EXPECT_LT(kf.Mahalanobis2(z, R), 30.0);  // measurements stay well inside a chi² gate
        kf.Update(z, R);
        ukf.Update(z, R);
        ASSERT_TRUE(SymmetricPositiveDefinite(kf.covariance())) << i;
        ASSERT_TRUE(SymmetricPositiveDefinite(ukf.covariance())) << i;
        // For this linear model the unscented filter is the Kalman filter.
        ASSERT_LT((kf.state() - ukf.state()).cwiseAbs().maxCoeff(), 1e-8) << i;
        ASSERT_LT((kf.covariance() - ukf.covariance()).cwiseAbs().maxCoeff(), 1e-10) << i;
        if (i >= 100) {
            Vector6d e;
            e << kf.position() - truth, kf.velocity() - v;
            nees += e.dot(kf.covariance().ldlt().solve(e));
            ++nees_n;
        }
    }
    // The filter's covariance describes its actual error (a conservative model: NEES <= 6).
    EXPECT_GT(nees / nees_n, 0.5);
    EXPECT_LT(nees / nees_n, 9.0);
    EXPECT_LT((kf.position() - truth).norm(), 0.05);
    EXPECT_LT((kf.velocity() - v).norm(), 0.5);
}

TEST(KalmanFilter, MahalanobisGrowsWithPredictionTimeAndGatesOutliers) {
    const Eigen::Matrix3d R = 1e-4 * Eigen::Matrix3d::Identity();
    KalmanFilter kf({0, 0, 0}, R);
    const Eigen::Vector3d z(0.5, 0, 0);
    const double near = kf.Mahalanobis2(z, R);
    kf.Predict(1.0);  // a second without measurements: the track is less certain
    EXPECT_LT(kf.Mahalanobis2(z, R), near);
    EXPECT_GT(KalmanFilter({0, 0, 0}, R).Mahalanobis2({3, 0, 0}, R), 1e4);
    kf.Predict(0.0);  // no time: no change
    kf.Predict(-1.0);
    EXPECT_TRUE(SymmetricPositiveDefinite(kf.covariance()));
    EXPECT_ERROR_CONTAINS(KalmanFilter(Eigen::Vector3d(NAN, 0, 0), R), "finite position");
}

TEST(AlphaBeta, ConvergesOnConstantVelocityAsAlgorithm2) {
    AlphaBetaFilter f({0, 0, 0});
    const Eigen::Vector3d v(0.8, 0.1, -0.2);
    for (int i = 1; i <= 200; ++i) f.Update(v * (i * 0.033), 0.033);
    EXPECT_LT((f.velocity() - v).norm(), 1e-3);
    EXPECT_LT((f.position() - v * (200 * 0.033)).norm(), 1e-3);
    // One step by hand: predicted = x + v dt; x += alpha r; v += beta r / dt.
    AlphaBetaFilter g({1, 0, 0}, 0.5, 0.2);
    g.Update({2, 0, 0}, 0.5);
    EXPECT_NEAR(g.position().x(), 1.5, 1e-12);
    EXPECT_NEAR(g.velocity().x(), 0.4, 1e-12);
    EXPECT_ERROR_CONTAINS(AlphaBetaFilter({0, 0, 0}, 1.5, 0.1), "alpha");
}

TEST(MovingAverage, AveragesTheLastK) {
    MovingAverageFilter maf(3);
    for (double x : {1.0, 2.0, 3.0, 10.0}) maf.Update({x, 0, 0});
    EXPECT_EQ(maf.size(), 3u);
    EXPECT_NEAR(maf.position().x(), 5.0, 1e-12);
    EXPECT_ERROR_CONTAINS(MovingAverageFilter(0), "window");
}

}  // namespace
}  // namespace percept::track
