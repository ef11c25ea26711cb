#include "percept/track/UnscentedKalmanFilter.hpp"

#include "percept/core/Error.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <vector>

namespace percept::track {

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

}  // namespace percept::track
