#include "percept/track/Filters.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <vector>

namespace percept::track {

namespace {

Matrix6d Transition(double dt) {
    Matrix6d F = Matrix6d::Identity();
    F.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
    return F;
}

Matrix6d ProcessNoise(double dt, double q) {
    Matrix6d Q = Matrix6d::Zero();
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    Q.topLeftCorner<3, 3>() = q * std::pow(dt, 4) / 4 * I;
    Q.topRightCorner<3, 3>() = q * std::pow(dt, 3) / 2 * I;
    Q.bottomLeftCorner<3, 3>() = q * std::pow(dt, 3) / 2 * I;
    Q.bottomRightCorner<3, 3>() = q * dt * dt * I;
    return Q;
}

void Symmetrize(Matrix6d& P) { P = 0.5 * (P + P.transpose()).eval(); }

}  // namespace

PositionVelocityState::PositionVelocityState(const Eigen::Vector3d& p, const Eigen::Matrix3d& cov,
                                             const MotionModelConfig& c)
    : motion_(c) {
    PERCEPT_ENSURE(p.allFinite() && cov.allFinite(), "a track must start from a finite position");
    PERCEPT_ENSURE(std::isfinite(c.initial_velocity_sigma) && c.initial_velocity_sigma > 0,
                   "initial_velocity_sigma must be a positive number of m/s, not {}", c.initial_velocity_sigma);
    PERCEPT_ENSURE(std::isfinite(c.accel_variance) && c.accel_variance >= 0,
                   "accel_variance must be a non-negative number of m²/s⁴, not {}", c.accel_variance);
    x_.head<3>() = p;
    x_.tail<3>().setZero();
    P_.setZero();
    P_.topLeftCorner<3, 3>() = cov;
    P_.bottomRightCorner<3, 3>() =
        c.initial_velocity_sigma * c.initial_velocity_sigma * Eigen::Matrix3d::Identity();
}

double PositionVelocityState::Mahalanobis2(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) const {
    const Eigen::Vector3d r = z - x_.head<3>();
    return r.dot((P_.topLeftCorner<3, 3>() + R).ldlt().solve(r));
}

KalmanFilter::KalmanFilter(const Eigen::Vector3d& p, const Eigen::Matrix3d& cov, const MotionModelConfig& c)
    : PositionVelocityState(p, cov, c) {}

void KalmanFilter::Predict(double dt) {
    if (dt <= 0) return;
    const Matrix6d F = Transition(dt);
    x_ = F * x_;
    P_ = F * P_ * F.transpose() + ProcessNoise(dt, motion_.accel_variance);
    Symmetrize(P_);
}

void KalmanFilter::Update(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) {
    const Eigen::Matrix3d S = P_.topLeftCorner<3, 3>() + R;
    const Eigen::Matrix<double, 6, 3> K = P_.leftCols<3>() * S.inverse();
    x_ += K * (z - x_.head<3>());
    // Joseph form: stays symmetric positive definite under rounding.
    Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
    H.leftCols<3>().setIdentity();
    const Matrix6d IKH = Matrix6d::Identity() - K * H;
    P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
    Symmetrize(P_);
}

UnscentedKalmanFilter::UnscentedKalmanFilter(const Eigen::Vector3d& p, const Eigen::Matrix3d& cov,
                                             const UkfConfig& c)
    : PositionVelocityState(p, cov, c.motion) {
    const double n = 6;
    lambda_ = c.alpha * c.alpha * (n + c.kappa) - n;
    PERCEPT_ENSURE(n + lambda_ > 0, "UKF sigma-point parameters give n + lambda <= 0");
    const double wm0 = lambda_ / (n + lambda_), wi = 1.0 / (2 * (n + lambda_));
    wm_.setConstant(wi);
    wc_.setConstant(wi);
    wm_(0) = wm0;
    wc_(0) = wm0 + (1 - c.alpha * c.alpha + c.beta);
}

UnscentedKalmanFilter UnscentedKalmanFilter::FromState(const Vector6d& state, const Matrix6d& covariance,
                                                       const UkfConfig& c) {
    PERCEPT_ENSURE(state.allFinite() && covariance.allFinite(), "a UKF state must be finite");
    UnscentedKalmanFilter f(Eigen::Vector3d(state.head<3>()), Eigen::Matrix3d(covariance.topLeftCorner<3, 3>()), c);
    f.x_ = state;
    f.P_ = covariance;
    Symmetrize(f.P_);
    return f;
}

UnscentedKalmanFilter::Moments UnscentedKalmanFilter::Transform(
    const std::function<Eigen::VectorXd(const Vector6d&)>& f) const {
    const Eigen::Matrix<double, 6, 13> X = SigmaPoints();
    std::vector<Eigen::VectorXd> Y;
    Y.reserve(13);
    for (int i = 0; i < 13; ++i) Y.push_back(f(X.col(i)));
    Moments m;
    m.mean = Eigen::VectorXd::Zero(Y[0].size());
    for (int i = 0; i < 13; ++i) m.mean += wm_(i) * Y[static_cast<std::size_t>(i)];
    m.covariance = Eigen::MatrixXd::Zero(m.mean.size(), m.mean.size());
    for (int i = 0; i < 13; ++i) {
        const Eigen::VectorXd d = Y[static_cast<std::size_t>(i)] - m.mean;
        m.covariance += wc_(i) * d * d.transpose();
    }
    return m;
}

Eigen::Matrix<double, 6, 13> UnscentedKalmanFilter::SigmaPoints() const {
    // The Cholesky factor of (n + λ) P; a covariance that rounding made slightly indefinite gets
    // a growing diagonal jitter; one that stays indefinite (or is not finite) is an error the
    // caller handles (the skeleton tracker restarts the joint).
    Eigen::LLT<Matrix6d> llt((6 + lambda_) * P_);
    const double scale = std::max(1e-12, P_.diagonal().cwiseAbs().maxCoeff());
    for (double jitter = 1e-10; llt.info() != Eigen::Success && jitter <= 1e-4 && P_.allFinite(); jitter *= 100)
        llt.compute((6 + lambda_) * (P_ + jitter * scale * Matrix6d::Identity()));
    PERCEPT_ENSURE(llt.info() == Eigen::Success && P_.allFinite() && x_.allFinite(),
                   "the UKF covariance is not positive definite (or not finite)");
    const Matrix6d L = llt.matrixL();
    Eigen::Matrix<double, 6, 13> X;
    X.col(0) = x_;
    for (int i = 0; i < 6; ++i) {
        X.col(1 + i) = x_ + L.col(i);
        X.col(7 + i) = x_ - L.col(i);
    }
    return X;
}

// The weighted sums of the unscented transform as matrix products (mean = X wm,
// P = D diag(wc) Dᵀ with D the deviations): the same arithmetic as the textbook loops over
// sigma points, in a form Eigen vectorizes.
void UnscentedKalmanFilter::Predict(double dt) {
    if (dt <= 0) return;
    const Eigen::Matrix<double, 6, 13> X = Transition(dt) * SigmaPoints();
    const Vector6d mean = X * wm_;
    const Eigen::Matrix<double, 6, 13> D = X.colwise() - mean;
    const Eigen::Matrix<double, 6, 13> DW = D.array().rowwise() * wc_.transpose().array();
    x_ = mean;
    P_.noalias() = DW.lazyProduct(D.transpose());
    P_ += ProcessNoise(dt, motion_.accel_variance);
    Symmetrize(P_);
    PERCEPT_ENSURE(x_.allFinite() && P_.allFinite(), "the UKF prediction is not finite");
}

void UnscentedKalmanFilter::Update(const Eigen::Vector3d& z, const Eigen::Matrix3d& R) {
    const Eigen::Matrix<double, 6, 13> X = SigmaPoints();
    const Eigen::Matrix<double, 3, 13> Z = X.topRows<3>();  // measurement: the position
    const Eigen::Vector3d zm = Z * wm_;
    const Eigen::Matrix<double, 3, 13> DZ = Z.colwise() - zm;
    const Eigen::Matrix<double, 6, 13> DX = X.colwise() - x_;
    const Eigen::Matrix<double, 3, 13> DZW = DZ.array().rowwise() * wc_.transpose().array();
    const Eigen::Matrix3d S = DZW.lazyProduct(DZ.transpose()) + R;
    const Eigen::Matrix<double, 6, 3> C = DX.lazyProduct(DZW.transpose());
    const Eigen::Matrix<double, 6, 3> K = C * S.inverse();
    x_ += K * (z - zm);
    P_ -= K * S * K.transpose();
    Symmetrize(P_);
    PERCEPT_ENSURE(x_.allFinite() && P_.allFinite(), "the UKF update is not finite");
}

std::optional<double> UnscentedKalmanFilter::UpdateNonlinear(const std::function<Eigen::VectorXd(const Vector6d&)>& h,
                                                             const Eigen::VectorXd& z, const Eigen::MatrixXd& R,
                                                             double gate) {
    PERCEPT_ENSURE(R.rows() == z.size() && R.cols() == z.size(), "the measurement covariance must be {0}x{0}",
                   z.size());
    const Eigen::Matrix<double, 6, 13> X = SigmaPoints();
    Eigen::MatrixXd Z(z.size(), 13);
    for (int i = 0; i < 13; ++i) {
        const Eigen::VectorXd zi = h(X.col(i));
        if (zi.size() != z.size() || !zi.allFinite()) return std::nullopt;
        Z.col(i) = zi;
    }
    const Eigen::VectorXd zm = Z * wm_;
    const Eigen::MatrixXd DZ = Z.colwise() - zm;
    const Eigen::MatrixXd DZW = DZ.array().rowwise() * wc_.transpose().array();
    const Eigen::MatrixXd S = DZW * DZ.transpose() + R;
    const Eigen::LDLT<Eigen::MatrixXd> S_ldlt(S);
    PERCEPT_ENSURE(S_ldlt.info() == Eigen::Success && S_ldlt.isPositive(),
                   "the innovation covariance is not positive definite");
    const Eigen::VectorXd innovation = z - zm;
    const double d2 = innovation.dot(S_ldlt.solve(innovation));
    if (!(d2 <= gate)) return d2;
    const Eigen::Matrix<double, 6, 13> DX = X.colwise() - x_;
    const Eigen::MatrixXd C = DX * DZW.transpose();               // 6 x m cross-covariance
    const Eigen::MatrixXd K = S_ldlt.solve(C.transpose()).transpose();  // C S^-1
    x_ += K * innovation;
    P_ -= K * S * K.transpose();
    Symmetrize(P_);
    PERCEPT_ENSURE(x_.allFinite() && P_.allFinite(), "the UKF update is not finite");
    return d2;
}

AlphaBetaFilter::AlphaBetaFilter(const Eigen::Vector3d& p, double alpha, double beta)
    : x_(p), alpha_(alpha), beta_(beta) {
    PERCEPT_ENSURE(alpha > 0 && alpha <= 1 && beta >= 0 && beta < 2, "need 0 < alpha <= 1 and 0 <= beta < 2");
}

void AlphaBetaFilter::Update(const Eigen::Vector3d& z, double dt) {
    if (dt <= 0) return;
    const Eigen::Vector3d predicted = x_ + v_ * dt;  // Algorithm 2, line 2
    const Eigen::Vector3d r = z - predicted;         // line 3
    x_ = predicted + alpha_ * r;                     // line 4
    v_ += beta_ * r / dt;                            // line 5
}

MovingAverageFilter::MovingAverageFilter(std::size_t k) : k_(k) {
    PERCEPT_ENSURE(k >= 1, "the moving average needs a window of at least 1");
}

void MovingAverageFilter::Update(const Eigen::Vector3d& z) {
    window_.push_back(z);
    sum_ += z;
    if (window_.size() > k_) {
        sum_ -= window_.front();
        window_.pop_front();
    }
}

Eigen::Vector3d MovingAverageFilter::position() const {
    return window_.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(sum_ / static_cast<double>(window_.size()));
}

}  // namespace percept::track
