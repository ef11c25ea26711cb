#include "percept/track/AlphaBetaFilter.hpp"
#include "percept/track/KalmanFilter.hpp"
#include "percept/track/MovingAverageFilter.hpp"
#include "percept/track/UnscentedKalmanFilter.hpp"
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

// The unscented transform with the filter's sigma points and weights, for several (alpha,
// kappa): exact for the mean of a quadratic and the covariance of a linear map (whatever the
// spread), exact in closed form for the covariance of a square, and within Monte-Carlo error
// of the true mean of a smooth non-linear map.
TEST(UnscentedKalmanFilter, UnscentedTransformMatchesExactAndMonteCarloMoments) {
    Vector6d m;
    m << 0.3, -0.2, 1.0, 0.5, 0.1, -0.4;
    Matrix6d P = Matrix6d::Zero();
    std::mt19937 rng(5);
    std::normal_distribution<double> n01(0, 1);
    Matrix6d A;
    for (int i = 0; i < 36; ++i) A(i / 6, i % 6) = 0.1 * n01(rng);
    P = A * A.transpose() + 0.01 * Matrix6d::Identity();
    const Eigen::LLT<Matrix6d> chol(P);
    const Matrix6d L = chol.matrixL();
    // Monte-Carlo moments of the non-linear map, once.
    auto smooth = [](const Vector6d& x) {
        Eigen::VectorXd y(3);
        y << std::sin(x(0)) + x(3), std::exp(0.5 * x(1)), x(0) * x(2) + x(4);
        return y;
    };
    const int kSamples = 400000;
    Eigen::VectorXd mc_mean = Eigen::VectorXd::Zero(3);
    for (int k = 0; k < kSamples; ++k) {
        Vector6d z;
        for (int i = 0; i < 6; ++i) z(i) = n01(rng);
        mc_mean += smooth(m + L * z);
    }
    mc_mean /= kSamples;
    for (const auto& [alpha, kappa] : {std::pair{1.0, 0.0}, std::pair{0.5, 0.0}, std::pair{1e-1, 3.0},
                                       std::pair{1.0, -3.0}, std::pair{2.0, 1.0}}) {
        UkfConfig c;
        c.alpha = alpha;
        c.kappa = kappa;
        const auto f = UnscentedKalmanFilter::FromState(m, P, c);
        // Quadratic: E[x0²] = m0² + P00, E[x1 x2] = m1 m2 + P12, E[x0 + x3²] = m0 + m3² + P33.
        const auto q = f.Transform([](const Vector6d& x) {
            Eigen::VectorXd y(3);
            y << x(0) * x(0), x(1) * x(2), x(0) + x(3) * x(3);
            return y;
        });
        EXPECT_NEAR(q.mean(0), m(0) * m(0) + P(0, 0), 1e-12) << alpha << " " << kappa;
        EXPECT_NEAR(q.mean(1), m(1) * m(2) + P(1, 2), 1e-12) << alpha << " " << kappa;
        EXPECT_NEAR(q.mean(2), m(0) + m(3) * m(3) + P(3, 3), 1e-12) << alpha << " " << kappa;
        // Linear: mean B m, covariance B P Bᵀ.
        Eigen::Matrix<double, 3, 6> B;
        for (int i = 0; i < 18; ++i) B(i / 6, i % 6) = 0.1 * (i % 7) - 0.3;
        const auto lin = f.Transform([&](const Vector6d& x) { return Eigen::VectorXd(B * x); });
        EXPECT_TRUE(lin.mean.isApprox(B * m, 1e-12));
        EXPECT_LT((lin.covariance - B * P * B.transpose()).norm(), 1e-12) << alpha << " " << kappa;
        // Smooth non-linear: the mean is exact to second order; the fourth-order residual here
        // (P ~ 0.07) and the Monte-Carlo error (~5e-4) are both below 2e-3.
        const auto nl = f.Transform(smooth);
        EXPECT_LT((nl.mean - mc_mean).cwiseAbs().maxCoeff(), 2e-3) << alpha << " " << kappa;
        // The covariance of y = x0² under a diagonal P, in closed form: the sigma points sit at
        // m ± sqrt(c) σ along each axis (c = n + λ = α²(n + κ)), which gives
        // Var = 4 m0² σ² + (α² (n + κ − 1) + β) σ⁴ (the Gaussian's own is 4 m0² σ² + 2 σ⁴: the two
        // agree when β = 2 − α²(n + κ − 1)). Every weight, wc0 and β
        // included, enters this number.
        for (double beta : {0.0, 2.0}) {
            UkfConfig cb = c;
            cb.beta = beta;
            const Matrix6d D = Eigen::Vector<double, 6>(0.04, 0.02, 0.03, 0.01, 0.05, 0.02).asDiagonal();
            const auto g = UnscentedKalmanFilter::FromState(m, D, cb);
            const auto sq = g.Transform([](const Vector6d& x) { return Eigen::VectorXd::Constant(1, x(0) * x(0)); });
            const double s2 = D(0, 0), n = 6;
            EXPECT_NEAR(sq.mean(0), m(0) * m(0) + s2, 1e-12);
            EXPECT_NEAR(sq.covariance(0, 0),
                        4 * m(0) * m(0) * s2 + (alpha * alpha * (n + kappa - 1) + beta) * s2 * s2, 1e-12)
                << alpha << " " << kappa << " " << beta;
        }
    }
}

TEST(UnscentedKalmanFilter, BadSettingsAndBrokenCovariancesAreClearErrors) {
    UkfConfig c;
    c.motion.initial_velocity_sigma = 0;
    EXPECT_ERROR_CONTAINS(UnscentedKalmanFilter(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), c),
                          "initial_velocity_sigma");
    c.motion.initial_velocity_sigma = -1;
    EXPECT_ERROR_CONTAINS(KalmanFilter(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), c.motion),
                          "initial_velocity_sigma");
    c = UkfConfig{};
    c.alpha = 0.1;
    c.kappa = -6;
    EXPECT_ERROR_CONTAINS(UnscentedKalmanFilter(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), c),
                          "n + lambda");
    // A covariance made indefinite by rounding (an eigenvalue of -1e-14) gets a jitter and works.
    Matrix6d P = 1e-2 * Matrix6d::Identity();
    P(0, 0) = -1e-14;
    auto rounding = UnscentedKalmanFilter::FromState(Vector6d::Zero(), P, UkfConfig{});
    rounding.Predict(0.033);
    EXPECT_TRUE(rounding.state().allFinite() && rounding.covariance().allFinite());
    // A clearly indefinite one is an error, not NaNs.
    P(0, 0) = -1.0;
    auto broken = UnscentedKalmanFilter::FromState(Vector6d::Zero(), P, UkfConfig{});
    EXPECT_ERROR_CONTAINS(broken.Predict(0.033), "not positive definite");
    EXPECT_ERROR_CONTAINS(broken.Update(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()), "not positive definite");
    Vector6d nan_state = Vector6d::Zero();
    nan_state(2) = std::nan("");
    EXPECT_ERROR_CONTAINS(UnscentedKalmanFilter::FromState(nan_state, Matrix6d::Identity(), UkfConfig{}), "finite");
}

TEST(UnscentedKalmanFilter, NonlinearUpdateEqualsTheLinearOneForAPositionAndGatesAPixel) {
    Matrix6d P = 0.04 * Matrix6d::Identity();
    P(0, 3) = P(3, 0) = 0.01;
    Vector6d x0;
    x0 << 0.2, -0.1, 4.0, 0.3, 0.0, 0.1;
    const Eigen::Vector3d z(0.25, -0.05, 4.1);
    const Eigen::Matrix3d R = 0.01 * Eigen::Matrix3d::Identity();
    auto linear = UnscentedKalmanFilter::FromState(x0, P, UkfConfig{});
    auto general = linear;
    linear.Update(z, R);
    const auto d2 = general.UpdateNonlinear([](const Vector6d& x) -> Eigen::VectorXd { return x.head<3>(); }, z, R);
    ASSERT_TRUE(d2);
    EXPECT_LT((linear.state() - general.state()).norm(), 1e-12);
    EXPECT_LT((linear.covariance() - general.covariance()).norm(), 1e-12);

    // A pixel through a pinhole camera at the origin looking along z (f = 500): the update
    // shrinks the spread across the ray much more than along it, and moves the point onto the
    // measured ray.
    auto project = [](const Vector6d& x) -> Eigen::VectorXd {
        if (x(2) < 0.05) return {};
        return Eigen::Vector2d(500 * x(0) / x(2) + 320, 500 * x(1) / x(2) + 240);
    };
    auto bearing = UnscentedKalmanFilter::FromState(x0, P, UkfConfig{});
    const Eigen::Vector2d pixel(500 * 0.15 / 4.0 + 320, 500 * -0.1 / 4.0 + 240);
    const auto pd2 = bearing.UpdateNonlinear(project, pixel, 4.0 * Eigen::Matrix2d::Identity(), 13.82);
    ASSERT_TRUE(pd2);
    EXPECT_LT(*pd2, 13.82);
    EXPECT_LT(bearing.covariance()(0, 0), 0.2 * P(0, 0));  // across the ray
    EXPECT_GT(bearing.covariance()(2, 2), 0.8 * P(2, 2));  // along it: one view cannot tell
    const Eigen::Vector3d p = bearing.position();
    EXPECT_NEAR(500 * p.x() / p.z() + 320, pixel.x(), 0.5);
    // A pixel far off is gated: the distance is returned, the state untouched.
    const Vector6d before = bearing.state();
    const auto far = bearing.UpdateNonlinear(project, Eigen::Vector2d(600, 240), 4.0 * Eigen::Matrix2d::Identity(), 13.82);
    ASSERT_TRUE(far);
    EXPECT_GT(*far, 13.82);
    EXPECT_EQ(bearing.state(), before);
    // Sigma points behind the camera: undefined, nothing updated.
    Vector6d behind = x0;
    behind(2) = 0.1;
    auto near_camera = UnscentedKalmanFilter::FromState(behind, P, UkfConfig{});
    EXPECT_FALSE(near_camera.UpdateNonlinear(project, pixel, Eigen::Matrix2d::Identity()));
    EXPECT_ERROR_CONTAINS(near_camera.UpdateNonlinear(project, pixel, Eigen::Matrix3d::Identity()), "2x2");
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
